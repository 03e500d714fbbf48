// SPDX-License-Identifier: Apache-2.0
#include "trace_follower.hpp"

#include <chrono>
#include <iostream>
#include <thread>

#include "cell_client.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/endpoint.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/runtime/trace_events.hpp"
#include "cli.hpp"

namespace cellnet::cli {

using nlohmann::json;

namespace {
constexpr auto NET_ANSWER_LIMIT = std::chrono::seconds(15);
}  // namespace

TraceFollower::TraceFollower(std::string cell, std::string tool, std::ostream& err)
    : cell_(std::move(cell)), tool_(std::move(tool)), err_(err) {}

std::uint64_t TraceFollower::read() const { return reader_ ? reader_->read() : 0; }
std::uint64_t TraceFollower::lost() const { return reader_ ? reader_->lost() : 0; }

/// A cell still starting its devices answers "busy" (its engine loop has not begun), so that is waited out, for
/// as long as a cell may take to start.
int TraceFollower::ask_net(json& answer) {
  const auto deadline = std::chrono::steady_clock::now() + NET_ANSWER_LIMIT;
  const std::string path = ipc::control_socket_path(ipc::segment_name(cell_));
  for (;;) {
    auto reply = ipc::control_request(path, {{"verb", "net"}, {"args", json::object()}});
    const bool busy = reply.ok() && !reply.value().value("ok", false) && reply.value().contains("error") &&
                      reply.value()["error"].value("code", "") == "busy";
    if (!busy || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return ask_cell(cell_, "net", json::object(), answer);
}

int TraceFollower::connect() {
  json answer;
  if (int rc = ask_net(answer); rc != OK) return rc;
  try {
    tables_ = NetTables::from_json(answer);
  } catch (const json::exception& error) {
    err_ << "cellnet " << tool_ << ": cell '" << cell_ << "' sent net tables this build cannot read: " << error.what()
         << "\n";
    return RUNTIME_FAULT;
  }
  auto segment = ipc::CellSegment::attach(ipc::segment_name(cell_), ipc::SegmentAccess::READ_ONLY);
  if (!segment) {
    const auto code = segment.error().code;
    err_ << "cellnet " << tool_ << ": " << segment.error().message << "\n";
    return code == ipc::ErrorCode::NO_SUCH_CELL || code == ipc::ErrorCode::STALE ? NO_CELL : RUNTIME_FAULT;
  }
  segment_ = std::make_unique<ipc::CellSegment>(std::move(segment.value()));
  // The answer's marking belongs to ring position `written` (taken on the engine thread, the ring's writer).
  // While the ring still holds the cell's first event, start there from the initial marking: the whole run.
  const std::uint64_t written = answer.at("trace").at("written").get<std::uint64_t>();
  std::vector<std::uint32_t> marking;
  if (written <= answer.at("trace").at("capacity").get<std::uint64_t>()) {
    start_ = 0;
    marking = tables_.initial;
  } else {
    start_ = written;
    marking = answer.at("marking").get<std::vector<std::uint32_t>>();
  }
  decoder_.emplace(tables_, std::move(marking));
  reader_.emplace(segment_->layout().trace, start_);
  held_ = answer.contains("held") && answer["held"].is_string() ? answer["held"].get<std::string>() : "";
  resync_at_.reset();
  reported_lost_ = 0;
  asked_samples_.clear();
  return OK;
}

bool TraceFollower::ask_quietly(const std::string& verb, const json& args, json& result) {
  // The cell may be gone already; that is no error worth a message.
  std::streambuf* saved = std::cerr.rdbuf(nullptr);
  const int rc = ask_cell(cell_, verb, args, result);
  std::cerr.rdbuf(saved);
  return rc == OK;
}

/// After a loss the marking is known again from the cell's answer at ring position `written` on.
void TraceFollower::ask_for_marking() {
  decoder_->forget_marking();
  json answer;
  if (!ask_quietly("net", json::object(), answer)) return;
  resync_at_ = answer.at("trace").at("written").get<std::uint64_t>();
  resync_marking_ = answer.at("marking").get<std::vector<std::uint32_t>>();
}

/// A device names a sample the first time it sends it: the cell knows the name by now.
void TraceFollower::learn_sample_name(const ipc::TraceEvent& event) {
  if (event.kind != static_cast<std::uint32_t>(runtime::TraceKind::SAMPLE) || event.subject < tables_.samples.size())
    return;
  // The cell names a sample before it writes its first event, so one question per id is enough; an id it does
  // not name (an older cell) is not asked about again at every event.
  if (!asked_samples_.insert(event.subject).second) return;
  json answer;
  if (ask_quietly("net", json::object(), answer)) tables_.update_samples(answer);
}

/// After a reload the events name places and transitions of the new net: its tables are fetched.
void TraceFollower::follow_reload(json& reload) {
  json answer;
  if (!ask_quietly("net", json::object(), answer)) return;  // the cell is gone: nothing more comes
  NetTables next;
  try {
    next = NetTables::from_json(answer);
  } catch (const json::exception& error) {
    err_ << "cellnet " << tool_ << ": the reloaded net's tables cannot be read: " << error.what() << "\n";
    return;
  }
  if (next.generation != reload.value("generation", std::uint64_t{0})) {
    err_ << tool_ << ": the cell reloaded again (now generation " << next.generation << ") before the "
         << tool_ << " read reload " << reload.value("generation", std::uint64_t{0})
         << "; events in between are named by the newer net\n";
  }
  // What `cellnet replay` needs to swap the same net in: its file and its signals.
  reload["net"] = {{"name", answer.at("net").value("name", "")}, {"file", answer.at("net").value("file", "")}};
  reload["signals"] = answer.at("signals");
  NetTables previous = std::move(tables_);
  tables_ = std::move(next);
  decoder_->follow_reload(previous);
  err_ << tool_ << ": following net " << answer.at("net").value("name", "") << " (generation " << tables_.generation
       << ")\n";
}

void TraceFollower::report_loss(const std::function<void(json&)>& on_event) {
  if (reader_->lost() == reported_lost_) return;
  const std::uint64_t count = reader_->lost() - reported_lost_;
  reported_lost_ = reader_->lost();
  json line = {{"type", "lost"}, {"count", count}, {"total", reported_lost_}};
  ask_for_marking();
  on_event(line);
}

bool TraceFollower::drain(const std::function<void(json&)>& on_event) {
  bool any = false;
  ipc::TraceEvent event;
  for (;;) {
    if (reader_->try_read(event) != ipc::TraceReadStatus::OK) break;
    report_loss(on_event);  // the loss happened before this event
    const std::uint64_t n = reader_->next() - 1;
    if (resync_at_ && n >= *resync_at_) {
      decoder_->set_marking(std::move(resync_marking_));
      resync_at_.reset();
    }
    learn_sample_name(event);
    for (json& decoded : decoder_->decode(event, n)) {
      if (decoded["type"] == "reload") follow_reload(decoded);
      on_event(decoded);
    }
    any = true;
  }
  report_loss(on_event);
  return any;
}

bool TraceFollower::cell_alive() const { return segment_ && ipc::lock_holder(segment_->fd(), 0) != 0; }

}  // namespace cellnet::cli
