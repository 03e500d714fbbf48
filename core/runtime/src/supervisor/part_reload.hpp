// SPDX-License-Identifier: Apache-2.0
#pragma once
// One controller's side of the on-line reload of a split cell: the phases the split launcher walks every part
// through (prepare, hold, check, commit, send, release; abort), so that all parts swap at one consistent point or
// none does (README "Reload of a split cell").

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "cellnet/runtime/split_plan.hpp"
#include "supervisor/cell_assembly.hpp"
#include "supervisor/reload.hpp"

namespace cellnet::runtime::detail {

/// A part's share of a split cell's reload.
class PartReload {
 public:
  /// For the part `cell` runs; `write_outbox` is the supervisor's write phase (before the swap).
  PartReload(Cell& cell, std::function<void()> write_outbox) : cell_(cell), write_outbox_(std::move(write_outbox)) {}

  /// Loads the new net ({"path", "text"?, "force"?}), splits it as the launcher does, and checks and analyses
  /// this controller's part as a whole cell's reload does (devices, deadlock, contact, properties); keeps it for
  /// commit(). Throws ipc::ControlError("refused") with FILE:LINE:COL lines.
  /// @note Control server thread (the analysis may take a while; the engine goes on firing).
  nlohmann::json prepare(const nlohmann::json& args);
  /// Holds the part: nothing fires and no new gate message goes out; incoming ones are still applied. Answers
  /// census().
  /// @note Engine thread.
  nlohmann::json hold();
  /// The gate messages this part sent and received, and whether any wait to be applied or sent.
  /// @note Engine thread.
  [[nodiscard]] nlohmann::json census() const;
  /// What keeps the held part from taking the prepared net (a marked place the new part lacks, a running
  /// command rebound, a shared variable), as ipc::ControlError("refused"); else {"ok": true}.
  /// @note Engine thread, held, once no gate message is in flight.
  nlohmann::json check() const;
  /// Swaps the prepared part in (still held) and binds the gates to the new split. Answers as a reload does.
  /// @note Engine thread, after check() passed in every part.
  nlohmann::json commit();
  /// Lets the gates out again: every owned gate is sent afresh under the new split (still nothing fires).
  /// @note Engine thread, once every part committed.
  nlohmann::json send();
  /// Ends the hold: the part fires again.
  /// @note Engine thread.
  nlohmann::json release();
  /// Calls the reload off: the prepared net is dropped, and the part sends and fires again on its old net.
  /// @note Engine thread.
  nlohmann::json abort();

 private:
  /// A prepared reload of this part.
  struct Pending {
    PreparedReload prepared;
    SplitPlan plan;
    std::size_t me = 0;
    std::shared_ptr<const net::CompiledNet> whole;
    net::Net net;  ///< the new whole net, as loaded: its places' controllers own the mutex places
  };
  [[nodiscard]] const Pending& pending() const;

  Cell& cell_;
  std::function<void()> write_outbox_;
  mutable std::mutex mutex_;  ///< pending_ is set on the server's thread and used on the engine's
  std::shared_ptr<const Pending> pending_;
};

}  // namespace cellnet::runtime::detail
