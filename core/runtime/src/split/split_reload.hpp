// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet reload SPLITCELL NET`: the split launcher's two-phase reload of every controller's part (prepare in
// every part, then hold, check and commit them all at one consistent point, or call it off in all).

#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "cellnet/ipc/result.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/hot_reload.hpp"
#include "cellnet/runtime/split_plan.hpp"

namespace cellnet::runtime::detail {

/// Sends one control request ({"verb", "args"}) to part `part` (plan order) and gives its answer object
/// ({"ok", "result"} or {"ok": false, "error"}), or why none came within `limit`.
using PartAsker = std::function<ipc::Result<nlohmann::json>(std::size_t part, const nlohmann::json& request,
                                                            std::chrono::milliseconds limit)>;

/// A running split cell as its reload sees it.
struct RunningSplit {
  const CellConfig* config = nullptr;  ///< the whole cell's
  SplitPlan plan;                      ///< the split of the net it runs
  NetIdentity identity;                ///< of the whole net it runs
  std::vector<std::string> part_cells;  ///< each controller's cell (`CELL.CONTROLLER`), in plan order
  /// How the parts are asked: empty for their control sockets on this machine (the launcher's way); a part
  /// started on its own asks the others over DDS (LonePart).
  PartAsker ask;
};

/// Reloads every part of `running` with the net of the `reload` request `args`: refused (ipc::ControlError
/// "refused", each controller's reason listed) when the new net does not split into the same controllers with
/// the same devices, or when any controller refuses its part; then no part swaps. On success `running` holds
/// the new plan and identity, and the answer is a reload's ({"generation", "old", "new", "partial",
/// "warnings"}) with each controller's answer under "controllers".
/// @note The launcher's control server thread; blocks while the parts answer (bounded).
nlohmann::json reload_split_cell(RunningSplit& running, const nlohmann::json& args, std::ostream& log);

}  // namespace cellnet::runtime::detail
