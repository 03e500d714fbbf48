// SPDX-License-Identifier: Apache-2.0
#pragma once
// Chrome trace-event JSON (chrome://tracing, Perfetto UI) of a traced cell: one track per device with one slice
// per action (command to end status), a `net` track with an instant per firing, alarm and breakpoint, a
// `signals` track with an instant per signal change, and a counter track per device sample (`arm.tool`,
// `hand.force`, `mobile.pose`, ...) plotting its values under the slices.

#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "trace_decoder.hpp"

namespace cellnet::cli {

/// Writes the trace as decoded events arrive; finish() closes it.
class ChromeTraceWriter {
 public:
  /// Writes the header and the track names.
  ChromeTraceWriter(std::ostream& out, const NetTables& tables);
  /// Adds one decoded event (`marking` and `device` events add nothing).
  void add(const nlohmann::json& event);
  /// Ends the slices still open at `end_ns` (marked unfinished) and closes the JSON.
  void finish(std::uint64_t end_ns);

 private:
  struct Open {
    double start_us;
    std::int64_t tid;
    std::string name;
    std::uint64_t seq;
  };
  void emit(const nlohmann::json& event);
  [[nodiscard]] double micros(std::uint64_t time_ns) const;
  [[nodiscard]] std::int64_t track_of(const nlohmann::json& device) const;
  [[nodiscard]] std::int64_t signals_track() const;

  std::ostream& out_;
  const NetTables& tables_;
  std::map<std::string, Open> open_;  ///< per action place
  bool first_ = true;
};

}  // namespace cellnet::cli
