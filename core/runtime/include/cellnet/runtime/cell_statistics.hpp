// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A cell's performance figures: activity durations, device utilisation, firings and the cycle time.

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cellnet/engine/engine.hpp"
#include "cellnet/net/compiled_net.hpp"

namespace cellnet::runtime {

/// Count, mean, min, max and 95th percentile (nearest rank) of a series of durations in seconds.
struct DurationFigures {
  std::uint64_t count = 0;
  double mean_s = 0;
  double min_s = 0;
  double max_s = 0;
  double p95_s = 0;
  /// The figures of `durations` (all zero when it is empty).
  static DurationFigures of(std::vector<double> durations);
};

/// The id of `net`'s `cycle:` transition, "" when it declares none.
std::string cycle_of(const net::CompiledNet& net);

/// What a cell did over time (paper section 2: "activities can be assigned an amount of time units to monitor
/// them in time for real performance evaluation"): per action place how long its commands took, per device its
/// busy share and idle time, per transition its firings, and the cycle time between successive firings of one
/// transition (the net's `cycle:` unless told another). One unit for every source: a live cell's write phase,
/// the journal read for a resume, and `cellnet stats` reading a record, so each figure has one definition.
/// Times are seconds of the cell clock.
/// @note Not thread-safe: a live cell's belongs to its engine thread.
class CellStatistics {
 public:
  /// Figures from cell time `from_s` on, measuring the cycle at `cycle` ("": no cycle).
  explicit CellStatistics(std::string cycle = "", double from_s = 0);
  CellStatistics(const CellStatistics& other);
  CellStatistics& operator=(const CellStatistics& other);
  CellStatistics(CellStatistics&&) noexcept = default;
  CellStatistics& operator=(CellStatistics&&) noexcept = default;
  ~CellStatistics() = default;

  /// The ids record() is given refer to `net` from now on (a reload keeps what was counted, by name).
  void use_net(const net::CompiledNet& net);
  /// Measures the cycle at `transition` from now on ("": none).
  void set_cycle(std::string transition);
  /// The cycle transition, "" when none.
  [[nodiscard]] const std::string& cycle() const { return cycle_; }

  /// `transition` fired at `time_s`.
  void fired(const std::string& transition, double time_s);
  /// The command `seq` of action place `place` went to `device` at `time_s`.
  void command_started(const std::string& place, const std::string& device, std::uint64_t seq, double time_s);
  /// The command `seq` of `place` ended (done or failed) at `time_s`; one the unit never saw start is ignored.
  void command_ended(const std::string& place, std::uint64_t seq, double time_s);
  /// Something happened at `time_s`: the figures cover the cell up to there at least.
  void saw_time(double time_s);

  /// A live cell's event of the net use_net() named: firings, commands and statuses count, the rest is ignored.
  /// @note The engine thread, in the write phase (it may allocate: never inside a firing).
  void record(const engine::EngineEvent& event);

  /// The place whose command `seq` is still running, by name, for each command that has not ended.
  [[nodiscard]] std::map<std::string, std::uint64_t> running() const;

  /// `{from_s, to_s, places: [...], devices: [...], transitions: [...], cycle}` up to `now_s` (later of it and the
  /// last time seen). The same object is `cellnet stats --json` and the live `status --json` key `stats`.
  [[nodiscard]] nlohmann::json to_json(double now_s) const;
  /// The tables `cellnet stats` prints.
  void print(std::ostream& out, double now_s) const;
  /// The exit summary's line on the cycle, or nothing when there is no cycle transition.
  void print_summary(std::ostream& out) const;

 private:
  struct Device {
    std::uint64_t commands = 0;
    std::uint32_t running = 0;  ///< commands running now
    double busy_since_s = 0;    ///< when `running` last went from 0 to 1
    double busy_s = 0;          ///< busy time up to busy_since_s
  };
  struct Place {
    std::string device;
    std::vector<double> durations;
    std::uint64_t running_seq = 0;  ///< 0 when none runs
    double running_since_s = 0;
  };
  struct Transition {
    std::uint64_t firings = 0;
  };
  void start(Place& place, std::uint64_t seq, double time_s);
  void end(Place& place, std::uint64_t seq, double time_s);
  void count_firing(Transition& transition, const std::string& name, double time_s);
  void rebind();
  [[nodiscard]] double to_s(double now_s) const { return now_s > last_s_ ? now_s : last_s_; }

  std::string cycle_;
  double from_s_ = 0;
  double last_s_ = 0;
  std::map<std::string, Place> places_;
  std::map<std::string, Device> devices_;
  std::map<std::string, Transition> transitions_;
  std::vector<double> cycle_firings_s_;  ///< when the cycle transition fired
  // The live cell's ids, resolved once per net (std::map nodes do not move): by place, transition, action.
  const net::CompiledNet* net_ = nullptr;
  std::vector<Place*> place_of_id_;
  std::vector<Transition*> transition_of_id_;
  std::int64_t cycle_id_ = -1;
};

}  // namespace cellnet::runtime
