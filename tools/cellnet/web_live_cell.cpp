// SPDX-License-Identifier: Apache-2.0
#include "web_live_cell.hpp"

#include <array>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <set>
#include <string_view>
#include <variant>

#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/ipc/wait_policy.hpp"
#include "cell_client.hpp"
#include "cli.hpp"
#include "net_layout_file.hpp"
#include "web_token.hpp"

namespace cellnet::cli {

using nlohmann::json;

namespace {

constexpr std::size_t LOG_LENGTH = 500;
/// Sample events passed on per frame (the world panel draws each detection, route point, pose); past that a
/// frame carries only each sample's latest value (`samples`), so a device sampling fast cannot flood a client.
constexpr std::size_t SAMPLES_PER_FRAME = 256;
constexpr auto STATUS_PERIOD = std::chrono::milliseconds(250);
constexpr auto REATTACH_PERIOD = std::chrono::seconds(1);
constexpr auto ACTION_TIMEOUT = std::chrono::milliseconds(5000);
/// A reload analyses the new net before it answers.
constexpr auto RELOAD_TIMEOUT = std::chrono::milliseconds(60000);

/// A page action and the control verb it is.
struct PageAction {
  std::string_view action;
  std::string_view verb;
  bool changes_cell;  ///< refused with --read-only
};

constexpr std::array<PageAction, 10> PAGE_ACTIONS{{
    {"why", "why", false},
    {"status", "status", false},
    {"signal", "signal", true},
    {"force", "force", true},
    {"release", "release", true},
    {"ack", "ack", true},
    {"choose", "choose", true},
    {"break", "break", true},
    {"continue", "continue", true},
    {"reload", "reload", true},
}};

json refusal(const json& id, const std::string& action, const std::string& code, const std::string& message) {
  return {{"type", "reply"}, {"id", id},    {"action", action},
          {"ok", false},     {"error", {{"code", code}, {"message", message}}}};
}

/// Asks the cell without a word on stderr: the caller reports.
ipc::Result<json> ask(const std::string& cell, const std::string& verb, const json& args,
                      std::chrono::milliseconds timeout) {
  return ipc::control_request(ipc::control_socket_path(ipc::segment_name(cell)), {{"verb", verb}, {"args", args}},
                              timeout);
}

/// A reload from the page names a file on the server's disk: its text goes along, as `cellnet reload` sends
/// it, so the cell checks what the server read (one too large for a request the cell reads from the same
/// path).
json reload_args(json args) {
  const std::string path = args.value("path", "");
  if (path.empty() || args.contains("text")) return args;
  (void)add_reload_net(args, path);  // an unreadable file: the cell reads the path and says why it cannot
  return args;
}

/// The positions of a `save_layout` request ({ID: [x, y]} of places and transitions of `net`), or what is wrong.
std::variant<LayoutPositions, std::string> layout_positions(const json& args, const json& net) {
  if (!args.contains("positions") || !args["positions"].is_object()) {
    return std::string("save_layout wants {positions: {ID: [x, y], ...}}");
  }
  std::set<std::string> ids;
  for (const auto* list : {&net["places"], &net["transitions"]}) {
    for (const auto& e : *list) ids.insert(e.value("id", ""));
  }
  LayoutPositions out;
  for (const auto& [id, at] : args["positions"].items()) {
    if (!ids.contains(id)) return "'" + id + "' is no place or transition of the running net";
    if (!at.is_array() || at.size() != 2 || !at[0].is_number() || !at[1].is_number()) {
      return "the position of '" + id + "' is not [x, y]";
    }
    out[id] = {at[0].get<double>(), at[1].get<double>()};
  }
  return out;
}

}  // namespace

WebLiveCell::WebLiveCell(std::string cell, bool read_only, std::string token, std::ostream& err)
    : cell_(std::move(cell)), read_only_(read_only), token_(std::move(token)), err_(err) {}

int WebLiveCell::attach() {
  follower_ = std::make_unique<TraceFollower>(cell_, "web", err_);
  if (int rc = follower_->connect(); rc != OK) {
    follower_.reset();
    return rc;
  }
  alive_ = true;
  reset_model();
  poll_status();
  return OK;
}

void WebLiveCell::reset_model() {
  // The follower starts at the cell's first event when the ring still holds it (then the counters count the whole
  // run), else now, from the marking of the cell's answer.
  const NetTables& tables = follower_->tables();
  const json& net = follower_->net_answer();
  const auto marking = follower_->start() == 0 ? tables.initial : net.at("marking").get<std::vector<std::uint32_t>>();
  marked_ = json::object();
  for (std::size_t p = 0; p < marking.size() && p < tables.places.size(); ++p) {
    if (marking[p] > 0) marked_[tables.places[p]] = marking[p];
  }
  firings_.clear();
  last_status_ = json::object();
  samples_ = json::object();
  log_.clear();
}

double WebLiveCell::now() const {
  return follower_ ? follower_->tables().cell_time(ipc::monotonic_ns()) : 0.0;
}

void WebLiveCell::take(json& event, json& batch) {
  const std::string type = event.value("type", "");
  if (type == "fire") {
    ++firings_[event.value("transition", "")];
  } else if (type == "marking") {
    marked_ = event["marked"];
  } else if (type == "status") {
    last_status_[event.value("place", "")] = {{"status", event["status"]}, {"message", event["message"]},
                                              {"seq", event["seq"]}, {"t", event["t"]}};
  } else if (type == "sample") {
    // Samples are coalesced per frame: the page draws the latest.
    const std::string key = event.value("device", "") + "." + event.value("sample", "");
    samples_[key] = {{"values", event["values"]}, {"t", event["t"]}};
    // Not in the log (they would crowd out the rest), but each goes to the page while the frame has room.
    if (frame_samples_++ < SAMPLES_PER_FRAME) batch.push_back(std::move(event));
    return;
  }
  log_.push_back(event);
  if (log_.size() > LOG_LENGTH) log_.pop_front();
  batch.push_back(std::move(event));
}

void WebLiveCell::poll_status() {
  auto reply = ask(cell_, "status", json::object(), std::chrono::milliseconds(1000));
  if (reply.ok() && reply.value().value("ok", false)) status_ = reply.value()["result"];
  next_status_ = std::chrono::steady_clock::now() + STATUS_PERIOD;
}

json WebLiveCell::cell_state_frame() const {
  return {{"type", "cell"}, {"state", alive_ ? "running" : "stopped"}, {"cell", cell_}, {"t", now()}};
}

void WebLiveCell::try_reattach(std::vector<std::string>& frames) {
  const auto clock = std::chrono::steady_clock::now();
  if (clock < next_attach_) return;
  next_attach_ = clock + REATTACH_PERIOD;
  // A cell that is not (yet) there is the expected case here: the follower's messages are not wanted.
  std::ostringstream quiet;
  std::streambuf* saved = std::cerr.rdbuf(quiet.rdbuf());
  auto follower = std::make_unique<TraceFollower>(cell_, "web", quiet);
  const int rc = follower->connect();
  std::cerr.rdbuf(saved);
  if (rc != OK) return;
  follower_ = std::move(follower);
  alive_ = true;
  reset_model();
  poll_status();
  err_ << "web: cell " << cell_ << " is running again (net " << follower_->net_answer().at("net").value("name", "")
       << ")\n";
  frames.push_back(snapshot());
}

std::vector<std::string> WebLiveCell::tick(bool clients_connected) {
  std::vector<std::string> frames;
  if (!alive_) {
    try_reattach(frames);
    return frames;
  }
  json batch = json::array();
  frame_samples_ = 0;
  bool reloaded = false;
  const auto take_all = [&](json& event) {
    if (event.value("type", "") == "reload") reloaded = true;
    take(event, batch);
  };
  follower_->drain(take_all);
  const bool stopped = !follower_->cell_alive();
  if (stopped) follower_->drain(take_all);  // what the supervisor wrote before it went
  if (reloaded) {
    // The page redraws the new net: a snapshot, whose log carries the reload itself.
    poll_status();
    frames.push_back(snapshot());
  } else if (!batch.empty()) {
    frames.push_back(json{{"type", "events"}, {"t", now()}, {"events", batch}, {"samples", samples_}}.dump());
  }
  if (stopped) {
    alive_ = false;
    next_attach_ = std::chrono::steady_clock::now() + REATTACH_PERIOD;
    err_ << "web: cell " << cell_ << " stopped; still serving, waiting for it to run again\n";
    frames.push_back(cell_state_frame().dump());
  } else if (clients_connected && std::chrono::steady_clock::now() >= next_status_) {
    poll_status();
    frames.push_back(json{{"type", "status"}, {"t", now()}, {"status", status_}}.dump());
  }
  return frames;
}

std::string WebLiveCell::snapshot() const {
  json counts = json::object();
  for (const auto& [transition, n] : firings_) counts[transition] = n;
  json log = json::array();
  for (const auto& e : log_) log.push_back(e);
  return json{{"type", "snapshot"},
              {"cell", cell_},
              {"state", alive_ ? "running" : "stopped"},
              {"read_only", read_only_},
              {"t", now()},
              {"net", follower_ ? follower_->net_answer() : json(nullptr)},
              {"marked", marked_},
              {"firings", counts},
              {"last_status", last_status_},
              {"samples", samples_},
              {"log", log},
              {"status", status_}}
      .dump();
}

std::string WebLiveCell::answer(const std::string& message, const std::string& client) {
  const json request = json::parse(message, nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    return refusal(nullptr, "", "malformed_request", "expected one JSON object {id, action, args}").dump();
  }
  const json id = request.contains("id") ? request["id"] : json(nullptr);
  const std::string action = request.value("action", "");
  const json args = request.contains("args") && request["args"].is_object() ? request["args"] : json::object();
  if (!token_.empty() && !tokens_equal(request.value("token", ""), token_)) {
    return refusal(id, action, "unauthorized", "the action carries no valid token").dump();
  }
  if (action == "save_layout") return save_layout_reply(id, args, client);
  const PageAction* known = nullptr;
  for (const auto& a : PAGE_ACTIONS) {
    if (a.action == action) known = &a;
  }
  if (known == nullptr) return refusal(id, action, "unknown_action", "no page action '" + action + "'").dump();
  if (known->changes_cell && read_only_) {
    return refusal(id, action, "read_only", "this page is read-only (cellnet web --read-only)").dump();
  }
  json asked = action == "reload" ? reload_args(args) : args;
  if (known->changes_cell) asked["client"] = "web " + client;  // the cell's log names who did it
  auto reply =
      ask(cell_, std::string(known->verb), asked, action == "reload" ? RELOAD_TIMEOUT : ACTION_TIMEOUT);
  if (known->changes_cell) {
    err_ << "web: " << client << " " << action << " " << args.dump() << " -> "
         << (reply.ok() ? (reply.value().value("ok", false) ? "ok" : "refused") : "no answer") << "\n";
  }
  if (!reply.ok()) {
    const bool gone = reply.error().code == ipc::ErrorCode::NO_SUCH_CELL;
    return refusal(id, action, gone ? "no_such_cell" : "not_answering", reply.error().message).dump();
  }
  const json& a = reply.value();
  if (!a.value("ok", false)) {
    const json error = a.contains("error") && a["error"].is_object() ? a["error"] : json::object();
    return refusal(id, action, error.value("code", "refused"), error.value("message", "no reason given")).dump();
  }
  if (known->changes_cell) poll_status();  // the page sees the action's effect with its answer
  return json{{"type", "reply"}, {"id", id}, {"action", action}, {"ok", true},
              {"result", a.contains("result") ? a["result"] : json(nullptr)}}
      .dump();
}

std::string WebLiveCell::save_layout_reply(const json& id, const json& args, const std::string& client) {
  if (read_only_) return refusal(id, "save_layout", "read_only", "this page is read-only (cellnet web --read-only)").dump();
  if (!follower_) return refusal(id, "save_layout", "no_such_cell", "cell '" + cell_ + "' is not running").dump();
  const json& net = follower_->net_answer();
  auto positions = layout_positions(args, net);
  if (const auto* wrong = std::get_if<std::string>(&positions)) return refusal(id, "save_layout", "bad_request", *wrong).dump();
  const auto& layout = std::get<LayoutPositions>(positions);
  const std::string file = net.at("net").value("file", "");
  const std::string failed = save_layout(file, layout);
  err_ << "web: " << client << " save_layout of " << layout.size() << " positions into " << file << " -> "
       << (failed.empty() ? "ok" : failed) << "\n";
  if (!failed.empty()) return refusal(id, "save_layout", "write_failed", failed).dump();
  return json{{"type", "reply"}, {"id", id}, {"action", "save_layout"}, {"ok", true},
              {"result", {{"file", file}, {"positions", layout.size()}}}}
      .dump();
}

}  // namespace cellnet::cli
