#pragma once
// The answers of the supervisor's live-operation verbs (why, forces, reload) that need no supervisor state.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/engine/engine.hpp"
#include "cellnet/runtime/hot_reload.hpp"

namespace cellnet::runtime::detail {

/// Most states the analysis of a reloaded net explores before it gives a partial verdict.
inline constexpr std::uint64_t RELOAD_MAX_STATES = 200'000;

/// `why`: {"transition", "enabled", "clauses": [{"clause", "subject", "text"}]}. An unknown transition throws
/// ipc::ControlError("no_such_transition") with a did-you-mean.
/// @note Engine thread.
nlohmann::json why_json(const engine::Engine& engine, const std::string& transition);

/// The forces of the engine: [{"signal", "value", "held"}], held being the value a release restores.
/// @note Engine thread.
nlohmann::json forces_json(const engine::Engine& engine);

/// A new net, loaded, compiled and analysed, ready to be swapped in on the engine thread.
struct PreparedReload {
  std::shared_ptr<const net::CompiledNet> net;
  NetIdentity identity;  ///< generation still 0: the swap sets it
  ReloadAnalysis analysis;
  std::vector<std::string> warnings;  ///< what --force let through
};

/// Reads the `reload` request ({"path", "text"?, "force"?}), loads and compiles the net, checks that every
/// action names one of `devices`, and analyses it. Throws ipc::ControlError("refused") naming FILE:LINE:COL
/// and what is wrong.
/// @note Control server thread (never the engine's: the analysis may take a while).
PreparedReload prepare_reload(const nlohmann::json& args, const std::string& cell,
                              const std::vector<std::string>& devices);

/// FILE:LINE:COL lines for each action of `net` that names a device the cell does not have.
std::vector<std::string> unknown_devices(const net::CompiledNet& net, const std::string& cell,
                                         const std::vector<std::string>& devices);

}  // namespace cellnet::runtime::detail
