// SPDX-License-Identifier: Apache-2.0
#pragma once
// What devices report through samples: the id each (device, sample name) gets in the trace, and the last value
// of every `summary.NAME` sample, which the supervisor prints at exit and shows in `status` (contract C3).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace cellnet::runtime::detail {

/// The samples a cell has seen and the summaries its devices report.
/// @note The engine thread only.
class DeviceReports {
 public:
  /// Records one sample of `device` taken at cell time `time_s`; returns its sample id for the trace.
  std::uint32_t record(const std::string& device, const std::string& name, std::span<const double> values,
                       double time_s);
  /// The last values of sample `name` of `device`; null when it never reported one.
  [[nodiscard]] const std::vector<double>* last_values(const std::string& device, const std::string& name) const;
  /// `[{id, device, name}]`: how a tracer names the ids of TraceKind::SAMPLE events.
  [[nodiscard]] nlohmann::json samples_json() const;
  /// `[{device, name, value, time_s, each_s}]`: the last value of every `summary.NAME` sample.
  [[nodiscard]] nlohmann::json reports_json() const;
  /// One `summary: 3 parts delivered (1.50 s each on the cell clock; device mobile)` line per report.
  void print_summary(std::ostream& out) const;
  /// Resume: the summaries a journal kept (`reports_json()` as it was journaled); malformed entries are skipped.
  void restore(const nlohmann::json& reports);
  /// Goes up by one whenever a summary changes (the journal keeps them when it moved).
  [[nodiscard]] std::uint64_t changes() const { return changes_; }

 private:
  struct Report {
    double value = 0;
    double time_s = 0;  ///< cell clock when the device reported it
  };
  using Key = std::pair<std::string, std::string>;  ///< device, sample name
  std::map<Key, std::uint32_t> ids_;
  std::vector<Key> names_;  ///< by id
  std::vector<std::vector<double>> last_;  ///< by id: the values last reported
  std::map<Key, Report> reports_;  ///< key: device, summary name without the `summary.` prefix
  std::uint64_t changes_ = 0;
};

}  // namespace cellnet::runtime::detail
