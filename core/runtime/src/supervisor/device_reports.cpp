// SPDX-License-Identifier: Apache-2.0
// Sample ids for the trace, and the summaries devices report (`summary.NAME` samples).
#include "supervisor/device_reports.hpp"

#include <cmath>
#include <cstdio>

namespace cellnet::runtime::detail {
namespace {

constexpr std::string_view SUMMARY_PREFIX = "summary.";

/// "parts_delivered" -> "parts delivered": a summary's name is written for the log.
std::string words_of(std::string name) {
  for (char& c : name) {
    if (c == '_') c = ' ';
  }
  return name;
}

std::string number_text(double value) {
  char text[64];
  if (std::abs(value) < 1e15 && value == std::floor(value)) {
    std::snprintf(text, sizeof text, "%.0f", value);
  } else {
    std::snprintf(text, sizeof text, "%g", value);
  }
  return text;
}

}  // namespace

std::uint32_t DeviceReports::record(const std::string& device, const std::string& name, std::span<const double> values,
                                    double time_s) {
  Key key{device, name};
  auto [it, added] = ids_.try_emplace(key, static_cast<std::uint32_t>(names_.size()));
  if (added) {
    names_.push_back(key);
    last_.emplace_back();
  }
  last_[it->second].assign(values.begin(), values.end());
  if (name.rfind(SUMMARY_PREFIX, 0) == 0 && !values.empty()) {
    reports_[{device, name.substr(SUMMARY_PREFIX.size())}] = Report{values.back(), time_s};
    ++changes_;
  }
  return it->second;
}

const std::vector<double>* DeviceReports::last_values(const std::string& device, const std::string& name) const {
  const auto it = ids_.find(Key{device, name});
  return it == ids_.end() ? nullptr : &last_[it->second];
}

nlohmann::json DeviceReports::samples_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t id = 0; id < names_.size(); ++id) {
    out.push_back({{"id", id}, {"device", names_[id].first}, {"name", names_[id].second}});
  }
  return out;
}

nlohmann::json DeviceReports::reports_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, report] : reports_) {
    nlohmann::json each = nullptr;
    if (report.value > 0) each = report.time_s / report.value;
    out.push_back({{"device", key.first},
                   {"name", key.second},
                   {"value", report.value},
                   {"time_s", report.time_s},
                   {"each_s", each}});
  }
  return out;
}

void DeviceReports::restore(const nlohmann::json& reports) {
  if (!reports.is_array()) return;
  for (const auto& r : reports) {
    if (!r.is_object() || !r.contains("device") || !r["device"].is_string() || !r.contains("name") ||
        !r["name"].is_string() || !r.contains("value") || !r["value"].is_number() || !r.contains("time_s") ||
        !r["time_s"].is_number()) {
      continue;
    }
    reports_[{r["device"].get<std::string>(), r["name"].get<std::string>()}] =
        Report{r["value"].get<double>(), r["time_s"].get<double>()};
  }
}

void DeviceReports::print_summary(std::ostream& out) const {
  for (const auto& [key, report] : reports_) {
    out << "summary: " << number_text(report.value) << " " << words_of(key.second) << " (";
    if (report.value > 0) {
      // Cell time to the last report, per unit: a part every 1.5 s of the cell clock.
      char each[64];
      std::snprintf(each, sizeof each, "%.2f", report.time_s / report.value);
      out << each << " s each on the cell clock; ";
    }
    out << "device " << key.first << ")\n";
  }
}

}  // namespace cellnet::runtime::detail
