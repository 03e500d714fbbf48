// SPDX-License-Identifier: Apache-2.0
#include "web_replay.hpp"

#include <nlohmann/json.hpp>

#include "cellnet/base/compiler_style.hpp"

namespace cellnet::cli {

using nlohmann::json;

bool WebReplay::load(const std::string& path, std::string& error) {
  if (!read_record_file(path, record_, error)) return false;
  if (!record_.header.contains("net") || !record_.header["net"].is_object()) {
    error = base::format_compiler_style({{path, 1, 1}, "the record's header carries no net"});
    return false;
  }
  try {
    (void)NetTables::from_json(record_.header["net"]);
  } catch (const json::exception& e) {
    error = base::format_compiler_style({{path, 1, 1}, std::string("the record's net cannot be read: ") + e.what()});
    return false;
  }
  file_ = path;
  return true;
}

std::string WebReplay::cell() const {
  return record_.header.value("cell", "");
}

std::string WebReplay::snapshot() const {
  const json& net = record_.header["net"];
  const NetTables tables = NetTables::from_json(net);
  // A record made from the cell's first event starts at the initial marking; one that joined later, at the
  // marking the cell answered then (its `net` answer, kept whole in the header).
  const bool from_start = record_.header.value("from_start", false);
  const auto marking = from_start || !net.contains("marking")
                           ? tables.initial
                           : net["marking"].get<std::vector<std::uint32_t>>();
  json marked = json::object();
  for (std::size_t p = 0; p < marking.size() && p < tables.places.size(); ++p) {
    if (marking[p] > 0) marked[tables.places[p]] = marking[p];
  }
  const double t0 = record_.events.empty() ? 0.0 : record_.events.front().value("t", 0.0);
  return json{{"type", "snapshot"},
              {"mode", "replay"},
              {"cell", cell()},
              {"state", "replay"},
              {"read_only", true},
              {"t", t0},
              {"net", net},
              {"marked", marked},
              {"firings", json::object()},
              {"last_status", json::object()},
              {"samples", json::object()},
              {"log", json::array()},
              {"status", nullptr},
              {"record",
               {{"file", file_},
                {"events", record_.events},
                {"lost", record_.lost},
                {"ended", record_.ended},
                {"end_reason", record_.end_reason},
                {"from_start", from_start}}}}
      .dump();
}

std::string WebReplay::answer(const std::string& message) const {
  const json request = json::parse(message, nullptr, false);
  const bool object = !request.is_discarded() && request.is_object();
  return json{{"type", "reply"},
              {"id", object && request.contains("id") ? request["id"] : json(nullptr)},
              {"action", object ? request.value("action", "") : ""},
              {"ok", false},
              {"error",
               {{"code", "replay"},
                {"message", "this page plays a record (cellnet web --replay): there is no cell"}}}}
      .dump();
}

}  // namespace cellnet::cli
