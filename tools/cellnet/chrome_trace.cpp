// SPDX-License-Identifier: Apache-2.0
#include "chrome_trace.hpp"

#include <algorithm>

namespace cellnet::cli {

using nlohmann::json;

namespace {
constexpr int PID = 1;
constexpr std::int64_t NET_TRACK = 0;  // devices are tracks 1..N in the cell's order, then the signals'

/// A sample's values as counter arguments: `value` for one, `0`, `1`, `2`, ... for the components of more, each
/// a series of its own in the viewer.
json counter_args(const json& values) {
  json args = json::object();
  if (!values.is_array()) return args;
  if (values.size() == 1) {
    args["value"] = values[0];
    return args;
  }
  for (std::size_t i = 0; i < values.size(); ++i) args[std::to_string(i)] = values[i];
  return args;
}
}  // namespace

ChromeTraceWriter::ChromeTraceWriter(std::ostream& out, const NetTables& tables) : out_(out), tables_(tables) {
  out_ << "{\"displayTimeUnit\":\"ms\",\"traceEvents\":[\n";
  const std::string cell = tables_.raw.value("cell", "cell");
  emit({{"ph", "M"}, {"pid", PID}, {"tid", NET_TRACK}, {"name", "process_name"}, {"args", {{"name", "cell " + cell}}}});
  emit({{"ph", "M"}, {"pid", PID}, {"tid", NET_TRACK}, {"name", "thread_name"}, {"args", {{"name", "net"}}}});
  for (std::size_t i = 0; i < tables_.devices.size(); ++i) {
    const auto tid = static_cast<std::int64_t>(i) + 1;
    emit({{"ph", "M"}, {"pid", PID}, {"tid", tid}, {"name", "thread_name"}, {"args", {{"name", tables_.devices[i]}}}});
    emit({{"ph", "M"}, {"pid", PID}, {"tid", tid}, {"name", "thread_sort_index"}, {"args", {{"sort_index", tid}}}});
  }
  emit({{"ph", "M"}, {"pid", PID}, {"tid", signals_track()}, {"name", "thread_name"}, {"args", {{"name", "signals"}}}});
  emit({{"ph", "M"}, {"pid", PID}, {"tid", signals_track()}, {"name", "thread_sort_index"},
        {"args", {{"sort_index", signals_track()}}}});
}

std::int64_t ChromeTraceWriter::signals_track() const { return static_cast<std::int64_t>(tables_.devices.size()) + 1; }

double ChromeTraceWriter::micros(std::uint64_t time_ns) const {
  return (static_cast<double>(time_ns) - static_cast<double>(tables_.clock_origin_ns)) / 1000.0;
}

std::int64_t ChromeTraceWriter::track_of(const json& device) const {
  if (!device.is_string()) return NET_TRACK;
  for (std::size_t i = 0; i < tables_.devices.size(); ++i) {
    if (tables_.devices[i] == device.get<std::string>()) return static_cast<std::int64_t>(i) + 1;
  }
  return NET_TRACK;
}

void ChromeTraceWriter::emit(const json& event) {
  out_ << (first_ ? "" : ",\n") << event.dump();
  first_ = false;
}

void ChromeTraceWriter::add(const json& e) {
  const std::string type = e.value("type", "");
  const double ts = micros(e.value("time_ns", std::uint64_t{0}));
  if (type == "command") {
    open_[e["place"].get<std::string>()] =
        Open{ts, track_of(e["device"]), e.value("command", "") + " " + e["place"].get<std::string>(), e.value("seq", 0ULL)};
  } else if (type == "status") {
    auto it = open_.find(e["place"].get<std::string>());
    if (it == open_.end()) return;
    emit({{"ph", "X"}, {"pid", PID}, {"tid", it->second.tid}, {"name", it->second.name}, {"cat", "action"},
          {"ts", it->second.start_us}, {"dur", std::max(0.0, ts - it->second.start_us)},
          {"args", {{"place", it->first}, {"cmd", it->second.seq}, {"status", e.value("status", "")}}}});
    open_.erase(it);
  } else if (type == "fire") {
    emit({{"ph", "i"}, {"s", "t"}, {"pid", PID}, {"tid", NET_TRACK}, {"name", e.value("transition", "")},
          {"cat", "fire"}, {"ts", ts}, {"args", {{"seq", e.value("seq", 0ULL)}}}});
  } else if (type == "alarm") {
    emit({{"ph", "i"}, {"s", "p"}, {"pid", PID}, {"tid", track_of(e["device"])}, {"name", e.value("alarm", "")},
          {"cat", "alarm"}, {"ts", ts}, {"args", {{"place", e.value("place", "")}}}});
  } else if (type == "signal") {
    const bool value = e.value("value", false);
    emit({{"ph", "i"}, {"s", "t"}, {"pid", PID}, {"tid", signals_track()},
          {"name", e.value("signal", "") + (value ? "=1" : "=0")}, {"cat", "signal"}, {"ts", ts},
          {"args", {{"signal", e.value("signal", "")}, {"value", value}}}});
  } else if (type == "sample") {
    // A counter track is per process and named: one per device sample.
    emit({{"ph", "C"}, {"pid", PID}, {"name", e.value("device", "") + "." + e.value("sample", "")}, {"cat", "sample"},
          {"ts", ts}, {"args", counter_args(e.value("values", json::array()))}});
  } else if (type == "break") {
    emit({{"ph", "i"}, {"s", "p"}, {"pid", PID}, {"tid", NET_TRACK},
          {"name", "break " + e.value("state", "") + " " + e.value("transition", "")}, {"cat", "break"}, {"ts", ts}});
  }
}

void ChromeTraceWriter::finish(std::uint64_t end_ns) {
  const double end = micros(end_ns);
  for (const auto& [place, open] : open_) {
    emit({{"ph", "X"}, {"pid", PID}, {"tid", open.tid}, {"name", open.name}, {"cat", "action"}, {"ts", open.start_us},
          {"dur", std::max(0.0, end - open.start_us)},
          {"args", {{"place", place}, {"cmd", open.seq}, {"status", "unfinished"}}}});
  }
  open_.clear();
  out_ << "\n]}\n";
  out_.flush();
}

}  // namespace cellnet::cli
