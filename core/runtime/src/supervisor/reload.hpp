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
#include "cellnet/net/net.hpp"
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

/// A `reload` request's net, loaded (not yet compiled).
struct ReloadRequest {
  net::Net net;
  std::string path;
  bool force = false;
};

/// Reads the `reload` request ({"path", "text"?, "force"?}) and loads its net. Throws
/// ipc::ControlError("malformed_request") or ("refused", FILE:LINE:COL and what is wrong).
/// @note Any thread.
ReloadRequest read_reload_request(const nlohmann::json& args);

/// Compiles `runs` (the net the cell will run: the request's, or a split cell's part of it), checks that every
/// action names one of `devices`, and analyses `whole` (the request's net: a part of a split net alone has no
/// say about deadlocks, its gates being the other parts' doing). Throws ipc::ControlError("refused").
/// @note Control server thread (never the engine's: the analysis may take a while).
PreparedReload prepare_reload(const ReloadRequest& request, const net::Net& runs, const std::string& cell,
                              const std::vector<std::string>& devices);

/// read_reload_request, then prepare_reload of its net for a whole cell.
/// @note Control server thread.
PreparedReload prepare_reload(const nlohmann::json& args, const std::string& cell,
                              const std::vector<std::string>& devices);

/// What keeps the running cell from taking `prepared` now (reload_refusals, the shared variables), as
/// FILE:LINE:COL lines ending in "(the old net keeps running)"; empty when nothing does.
/// @note Engine thread.
std::string swap_refusals(const Cell& cell, const PreparedReload& prepared);

/// The engine thread's half of a reload: refuses (ipc::ControlError "refused") what would drop state, else
/// continues the engine on the new net, rebinds the router, redefines the variables, starts the journal anew.
/// The caller has written the old engine's outbox out (its events name the old net). Returns the verb's answer.
/// @note Engine thread, between two firings.
nlohmann::json swap_net(Cell& cell, const PreparedReload& prepared);

}  // namespace cellnet::runtime::detail
