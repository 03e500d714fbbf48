// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hot reload of a running cell (issue 7): a new net loaded and analysed off the engine thread, then swapped in
// between two firings.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/runtime/hot_reload.hpp"
#include "supervisor/cell_assembly.hpp"

namespace cellnet::runtime::detail {

/// Most states the analysis of a reloaded net explores before it gives a partial verdict.
inline constexpr std::uint64_t RELOAD_MAX_STATES = 200'000;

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

/// The engine thread's half of a reload: refuses (ipc::ControlError "refused") what would drop state, else
/// continues the engine on the new net, rebinds the router, redefines the variables, starts the journal anew.
/// The caller has written the old engine's outbox out (its events name the old net). Returns the verb's answer.
/// @note Engine thread, between two firings.
nlohmann::json swap_net(Cell& cell, const PreparedReload& prepared);

}  // namespace cellnet::runtime::detail
