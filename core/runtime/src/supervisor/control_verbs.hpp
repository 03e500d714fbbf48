// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cell's control socket verbs (status, signal, force, why, reload, net, break, ...) and their JSON views,
// and the queue that runs them on the engine thread.

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <queue>
#include <string>

#include "supervisor/cell_assembly.hpp"
#include "supervisor/part_reload.hpp"
#include "supervisor/reload.hpp"

namespace cellnet::runtime::detail {

/// Answers the control socket. A verb that reads or changes the running cell is posted to the engine thread and
/// runs there between two cycles (run_tasks); the client's thread waits for the answer.
class ControlVerbs {
 public:
  /// What only the supervisor's loop can do, asked for by a verb.
  struct Hooks {
    std::function<void(const std::string& by)> emergency_stop;  ///< estop: every device told to stop
    std::function<bool()> quiet;                                ///< the net quiescent and no command running
    std::function<void()> write_outbox;  ///< the write phase, before a reload's swap and a choice
    /// Another controller of the split cell raised unhandled alarm `alarm`: every device here stops and the
    /// part holds until it is acknowledged.
    std::function<void(const std::string& alarm, const std::string& controller)> remote_alarm;
  };

  ControlVerbs(Cell& cell, Hooks hooks)
      : cell_(cell), hooks_(std::move(hooks)), part_reload_(cell, [this] { hooks_.write_outbox(); }) {}
  /// Registers every verb on the cell's control server.
  /// @note Before the server's clients are let in (assembly), on the engine thread.
  void register_verbs();
  /// Runs the posted verbs.
  /// @note The engine thread.
  void run_tasks();
  /// True when a verb waits to run.
  /// @note Any thread.
  [[nodiscard]] bool tasks_pending() const { return tasks_pending_.load(std::memory_order_acquire); }
  /// A part's split view for `status`: idle, gate messages exchanged; null for a whole cell.
  /// @note The engine thread.
  [[nodiscard]] nlohmann::json split_json() const;

 private:
  nlohmann::json post(std::function<nlohmann::json()> task, std::chrono::milliseconds limit);
  nlohmann::json post(std::function<nlohmann::json()> task);
  [[nodiscard]] net::SignalId signal_named(const nlohmann::json& args, const char* key, bool external_only) const;
  [[nodiscard]] nlohmann::json status_json() const;
  [[nodiscard]] nlohmann::json net_json() const;
  nlohmann::json signal_verb(const nlohmann::json& args);
  nlohmann::json reload_verb(const nlohmann::json& args);
  /// `split_reload` {"phase", ...}: one phase of the split launcher's reload of the whole split cell (PartReload).
  nlohmann::json split_reload_verb(const nlohmann::json& args);
  nlohmann::json choose_verb(const std::string& transition);
  nlohmann::json ack_verb(const nlohmann::json& args);
  void register_live_ops_verbs();
  /// Registers a verb that changes the cell: a request carrying `client` (who asked, e.g. "web
  /// 127.0.0.1:41234") is logged with it before it runs.
  void register_operator_verb(const std::string& verb,
                              std::function<nlohmann::json(const nlohmann::json& args)> handler);
  void register_trace_verbs();
  void register_lifecycle_verbs();
  void register_teach_verbs();
  void require_breakpoints() const;
  void require_teach() const;
  /// `teach`: a command to a device outside the net (`cellnet teach`'s jog), refused unless the cell allows it.
  nlohmann::json teach_verb(const nlohmann::json& args);

  Cell& cell_;
  Hooks hooks_;
  PartReload part_reload_;  ///< used by a part of a split cell only
  std::mutex tasks_mutex_;
  std::queue<std::function<void()>> tasks_;
  std::atomic<bool> tasks_pending_{false};
  bool estop_ = false;  ///< the operator's emergency stop is on (`signal estop`): nothing is jogged  ///< set by a control thread with the doorbell, cleared by run_tasks
};

}  // namespace cellnet::runtime::detail
