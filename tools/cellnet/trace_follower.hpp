// SPDX-License-Identifier: Apache-2.0
#pragma once
// Following a running cell's trace ring from outside: the cell's net tables, a read-only mapping of its segment,
// and the events decoded to JSON, across losses, new sample names and reloads. `cellnet trace` and `cellnet web`
// both read a cell through it.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "cellnet/ipc/cell_segment.hpp"
#include "trace_decoder.hpp"

namespace cellnet::cli {

/// One attachment to one running cell's trace ring.
/// @note Not thread-safe: one thread connects, drains and checks liveness. Every call but drain() may block on
///       the cell's control socket (bounded, at most a few seconds).
class TraceFollower {
 public:
  /// `tool` prefixes the notes written to `err` ("trace", "web").
  TraceFollower(std::string cell, std::string tool, std::ostream& err);
  TraceFollower(const TraceFollower&) = delete;  // the decoder refers to the tables inside
  TraceFollower& operator=(const TraceFollower&) = delete;

  /// Asks the cell for its net (waiting out a cell still starting) and maps its segment. Follows from the cell's
  /// first event while the ring still holds it, else from now. Returns OK, NO_CELL or RUNTIME_FAULT.
  int connect();
  /// Decodes every event there is to read, each object handed to `on_event` (a loss first as {"type": "lost",
  /// "count", "total"}); returns true when something was read.
  bool drain(const std::function<void(nlohmann::json&)>& on_event);
  /// True while the cell's supervisor still holds its segment.
  [[nodiscard]] bool cell_alive() const;

  /// The cell's last `net` answer: the tables of the net now followed.
  [[nodiscard]] const nlohmann::json& net_answer() const { return tables_.raw; }
  [[nodiscard]] const NetTables& tables() const { return tables_; }
  /// The ring position the follower started at.
  [[nodiscard]] std::uint64_t start() const { return start_; }
  /// Events read and events lost so far.
  [[nodiscard]] std::uint64_t read() const;
  [[nodiscard]] std::uint64_t lost() const;
  /// The transition the engine was held before when the follower connected, empty when none.
  [[nodiscard]] const std::string& held_at_connect() const { return held_; }

 private:
  int ask_net(nlohmann::json& answer);
  bool ask_quietly(const std::string& verb, const nlohmann::json& args, nlohmann::json& result);
  void ask_for_marking();
  void learn_sample_name(const ipc::TraceEvent& event);
  void follow_reload(nlohmann::json& reload);
  void report_loss(const std::function<void(nlohmann::json&)>& on_event);

  std::string cell_;
  std::string tool_;
  std::ostream& err_;
  NetTables tables_;
  std::set<std::uint32_t> asked_samples_;  ///< sample ids whose name was asked for
  std::unique_ptr<ipc::CellSegment> segment_;
  std::optional<TraceDecoder> decoder_;
  std::optional<ipc::CellTraceReader> reader_;
  std::uint64_t start_ = 0;
  std::uint64_t reported_lost_ = 0;
  std::string held_;
  std::optional<std::uint64_t> resync_at_;  ///< after a loss: where the marking below holds
  std::vector<std::uint32_t> resync_marking_;
};

}  // namespace cellnet::cli
