// SPDX-License-Identifier: Apache-2.0
#include "trace_record.hpp"

#include <chrono>
#include <fstream>
#include <iterator>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/base/hash.hpp"

namespace cellnet::cli {

using nlohmann::json;

std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return "fnv1a64:" + base::to_hex(base::fnv1a64(bytes));
}

json record_header(const NetTables& tables, std::uint64_t start_event) {
  const std::string net_file = tables.raw.at("net").value("file", "");
  const std::string config = tables.raw.value("config", "");
  return {{"type", "header"},
          {"format", "cellnet-record"},
          {"version", 1},
          {"cell", tables.raw.value("cell", "")},
          {"net_file", net_file},
          {"net_hash", file_hash(net_file)},
          {"config", config},
          {"config_hash", file_hash(config)},
          {"start_event", start_event},
          {"from_start", start_event == 0},
          {"recorded_at_unix", std::chrono::duration_cast<std::chrono::seconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count()},
          {"net", tables.raw}};
}

bool read_record_file(const std::string& path, Record& record, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = base::format_compiler_style({{path, 1, 1}, "cannot read the record"});
    return false;
  }
  return read_record(in, path, record, error);
}

bool read_record(std::istream& in, const std::string& file, Record& record, std::string& error) {
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      error = base::format_compiler_style(
          {{file, static_cast<int>(number), 1}, "not a JSON object (is this a cellnet record?)"});
      return false;
    }
    const std::string type = j.value("type", "");
    if (number == 1) {
      if (type != "header" || j.value("format", "") != "cellnet-record") {
        error = base::format_compiler_style(
            {{file, 1, 1}, "not a cellnet record (the first line must be the `header` of format cellnet-record)"});
        return false;
      }
      if (j.value("version", 0) != 1) {
        error = base::format_compiler_style(
            {{file, 1, 1}, "record version " + j.value("version", json(0)).dump() + "; this build reads version 1"});
        return false;
      }
      record.header = std::move(j);
      continue;
    }
    if (type == "lost") {
      record.lost += j.value("count", std::uint64_t{0});
    } else if (type == "end") {
      record.ended = true;
      record.end_reason = j.value("reason", "");
    } else {
      record.events.push_back(std::move(j));
      record.event_lines.push_back(number);
    }
  }
  if (number == 0) {
    error = base::format_compiler_style({{file, 1, 1}, "empty file, not a cellnet record"});
    return false;
  }
  return true;
}

}  // namespace cellnet::cli
