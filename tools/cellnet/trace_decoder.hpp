// SPDX-License-Identifier: Apache-2.0
#pragma once
// Names for the trace ring's numbers: the net tables a cell sends (`net` verb), and the decoding of each
// ipc::TraceEvent into one JSON object (the --json line and the record line) and one readable line.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cellnet/ipc/trace_ring.hpp"

namespace cellnet::cli {

/// A signal of the traced net.
struct TracedSignal {
  std::string name;
  std::string kind;  ///< signal, place, done, failed, timeout
  bool alarm = false;  ///< an action's alarm signal (raised by a timeout, cleared by ack)
};

/// The net of a running cell as its `net` answer describes it.
struct NetTables {
  nlohmann::json raw;  ///< the answer itself, kept whole for the record header
  std::vector<std::string> places, transitions, devices;
  std::vector<std::int64_t> place_device;  ///< -1 when the place has no action
  std::vector<std::string> place_command;
  std::vector<std::uint32_t> initial;  ///< per place: its tokens in the initial marking
  std::vector<TracedSignal> signals;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> inputs, outputs;  ///< (place, weight)
  std::vector<std::string> samples;  ///< by sample id: the sample's name (its device is in the event)
  std::uint64_t generation = 0;      ///< the reload generation of the net these tables describe
  std::int64_t clock_origin_ns = 0;
  double time_scale = 1;

  /// Reads a `net` answer; throws nlohmann::json::exception when it is malformed.
  static NetTables from_json(const nlohmann::json& answer);
  /// Takes the sample names of a later `net` answer (a device names a new sample the first time it sends it).
  void update_samples(const nlohmann::json& answer);
  /// Cell-clock seconds of a trace time stamp.
  [[nodiscard]] double cell_time(std::uint64_t time_ns) const;
};

/// Turns trace events into JSON objects, following the marking through the firings.
class TraceDecoder {
 public:
  /// `marking` is the marking at the first event that will be decoded.
  TraceDecoder(const NetTables& tables, std::vector<std::uint32_t> marking);
  /// The objects for event number `n`: one, or for a firing whose marking is known two (`fire`, `marking`).
  std::vector<nlohmann::json> decode(const ipc::TraceEvent& event, std::uint64_t n);
  /// Lost events make the marking unknown: no `marking` objects until set_marking().
  void forget_marking() { marking_known_ = false; }
  /// The marking at the next event to be decoded.
  void set_marking(std::vector<std::uint32_t> marking);
  /// The tables changed to those of a reloaded net, whose marking is `previous`'s carried over by place name
  /// (a place only the new net has starts with its initial tokens, as the supervisor does).
  void follow_reload(const NetTables& previous);

 private:
  [[nodiscard]] std::string name_of(const std::vector<std::string>& names, std::uint64_t index) const;
  /// Takes a STATUS_TEXT event's part of the message of the status that follows it.
  void add_status_text(const ipc::TraceEvent& event);
  /// Takes a SAMPLE_VALUES event's values of the sample that follows it.
  void add_sample_values(const ipc::TraceEvent& event);
  /// A SAMPLE event's values: its own first three and those of the SAMPLE_VALUES events before it, when they
  /// all came (else only the first three; `count` says how many it had).
  nlohmann::json sample_values(const ipc::TraceEvent& event);
  const NetTables& tables_;
  std::vector<std::uint32_t> marking_;
  bool marking_known_ = true;
  std::uint64_t status_text_seq_ = 0;  ///< the command whose message status_text_ is, 0 when none
  std::string status_text_;
  std::uint32_t more_sample_ = 0;  ///< the sample id whose further values more_values_ are
  std::vector<double> more_values_;  ///< values 3, 4, ... of the sample that follows
};

/// The readable line of one decoded event (no newline).
std::string event_line(const nlohmann::json& event);

/// What `--device` and `--place` keep.
struct TraceFilter {
  std::string device;
  std::string place;
  /// True when the event concerns the device and the place asked for (an empty filter keeps everything).
  [[nodiscard]] bool keeps(const nlohmann::json& event, const NetTables& tables) const;
};

}  // namespace cellnet::cli
