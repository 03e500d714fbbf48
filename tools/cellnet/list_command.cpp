// SPDX-License-Identifier: Apache-2.0
// `cellnet list [--json] [--clean]`: the cells running on this machine, found from their control sockets; a
// socket whose cell died is reported as stale, and --clean removes it.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cellnet/ipc/cell_directory.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

/// One cell answers within this; a busy or hung one is reported as not answering, and the next is asked.
constexpr std::chrono::milliseconds IDENTIFY_LIMIT{1500};

/// What one control socket says about its cell: a row of the list.
json describe(const ipc::FoundCell& found) {
  json row{{"name", found.cell}, {"state", "running"}, {"pid", nullptr},   {"net", nullptr},
           {"uptime_s", nullptr}, {"part_of", nullptr}, {"parts", json::array()}, {"socket", found.socket_path}};
  auto answer = ipc::control_request(found.socket_path, {{"verb", "identify"}}, IDENTIFY_LIMIT);
  if (answer.ok() && answer.value().value("ok", false) && answer.value()["result"].is_object()) {
    const json& r = answer.value()["result"];
    row["pid"] = r.value("pid", json(nullptr));
    row["net"] = r.contains("net") && r["net"].is_object() ? r["net"].value("name", json(nullptr)) : json(nullptr);
    row["uptime_s"] = r.value("uptime_s", json(nullptr));
    row["part_of"] = r.value("part_of", json(nullptr));
    row["parts"] = r.value("parts", json::array());
    return row;
  }
  if (answer.ok()) {
    // It answers but not this verb (a cell of an older cellnet, or an engine too busy to say).
    row["note"] = answer.value().value("error", json::object()).value("message", std::string("refused identify"));
    return row;
  }
  const ipc::CreatorState creator = ipc::creator_state(found.segment);
  switch (answer.error().code) {
    case ipc::ErrorCode::NO_SUCH_CELL:
      // Nobody listens. Dead only if nobody holds the segment either: a cell between making its segment and
      // listening on its socket is starting, not stale.
      row["state"] = creator == ipc::CreatorState::GONE      ? "stale"
                     : creator == ipc::CreatorState::ALIVE ? "starting"
                                                           : "unreachable";
      break;
    case ipc::ErrorCode::TIMEOUT:
      row["state"] = "not_answering";
      break;
    default:
      row["state"] = "unreachable";
      row["note"] = answer.error().message;
      break;
  }
  return row;
}

std::string text_or_dash(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f s", v.get<double>());
    return buffer;
  }
  return "-";
}

class ListCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "list",
        "The cells running on this machine, found from their control sockets in /dev/shm: name, state, pid, "
        "uptime, net, and the controllers of a split cell. State is running, starting, not_answering, "
        "unreachable (another user's cell), or stale (the socket of a cell that died)");
    sub->add_flag("--json", json_,
                  "one JSON list, each cell {name, state, pid, net, uptime_s, part_of, parts, socket} (null when "
                  "unknown)");
    sub->add_flag("--clean", clean_,
                  "remove the stale sockets (their segments stay, for `cellnet run --resume`)");
    return sub;
  }

  int run() override {
    json rows = json::array();
    int rc = OK;
    for (const auto& found : ipc::find_cells()) {
      json row = describe(found);
      if (clean_ && row["state"] == "stale") {
        if (::unlink(found.socket_path.c_str()) == 0 || errno == ENOENT) {
          row["removed"] = true;
        } else {
          std::cerr << "cellnet list: cannot remove " << found.socket_path << ": " << std::strerror(errno) << "\n";
          row["removed"] = false;
          rc = RUNTIME_FAULT;
        }
      }
      rows.push_back(std::move(row));
    }
    if (json_) {
      std::cout << rows.dump(-1, ' ', false, json::error_handler_t::replace) << "\n";
      return rc;
    }
    if (rows.empty()) {
      std::cout << "no cell runs on this machine\n";
      return rc;
    }
    int name_width = 24;
    for (const auto& row : rows) {
      name_width = std::max(name_width, static_cast<int>(row["name"].get<std::string>().size()));
    }
    std::printf("%-*s %-13s %-8s %-10s %-16s %s\n", name_width, "NAME", "STATE", "PID", "UPTIME", "NET", "SPLIT");
    for (const auto& row : rows) {
      std::string split;
      if (row["part_of"].is_string()) split = "part of " + row["part_of"].get<std::string>();
      for (const auto& p : row["parts"]) split += (split.empty() ? "parts: " : ", ") + text_or_dash(p);
      if (row.value("removed", false)) split += (split.empty() ? "" : "; ") + std::string("socket removed");
      if (row["state"] == "stale" && !row.value("removed", false))
        split += (split.empty() ? "" : "; ") + std::string("`cellnet list --clean` removes it");
      if (row.contains("note")) split += (split.empty() ? "" : "; ") + text_or_dash(row["note"]);
      std::printf("%-*s %-13s %-8s %-10s %-16s %s\n", name_width, row["name"].get<std::string>().c_str(),
                  row["state"].get<std::string>().c_str(), text_or_dash(row["pid"]).c_str(),
                  text_or_dash(row["uptime_s"]).c_str(), text_or_dash(row["net"]).c_str(), split.c_str());
    }
    return rc;
  }

 private:
  bool json_ = false;
  bool clean_ = false;
};

}  // namespace

std::unique_ptr<Command> make_list_command() { return std::make_unique<ListCommand>(); }

}  // namespace cellnet::cli
