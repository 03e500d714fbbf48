#include "tracer.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "cell_client.hpp"
#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/endpoint.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/runtime/trace_events.hpp"
#include "chrome_trace.hpp"
#include "cli.hpp"
#include "trace_decoder.hpp"
#include "trace_record.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) {
  g_interrupted.store(true);
}

constexpr auto IDLE_SLEEP = std::chrono::microseconds(500);
constexpr auto LIVENESS_PERIOD = std::chrono::milliseconds(20);
constexpr auto NET_ANSWER_LIMIT = std::chrono::seconds(15);

/// One tracing session: the mapping, the reader, the outputs.
class Tracer {
 public:
  Tracer(const TraceOptions& options, std::ostream& out, std::ostream& err)
      : options_(options), out_(out), err_(err) {}

  int run() {
    if (int rc = connect(); rc != OK) return rc;
    if (int rc = open_outputs(); rc != OK) return rc;
    if (int rc = arm_breakpoints(); rc != OK) return rc;
    const std::string reason = follow();
    finish(reason);
    return OK;
  }

 private:
  /// Asks for the net tables; a cell still starting its devices answers "busy" (its engine loop has not
  /// begun), so that is waited out, for as long as a cell may take to start.
  int ask_net(json& answer) {
    const auto deadline = std::chrono::steady_clock::now() + NET_ANSWER_LIMIT;
    const std::string path = ipc::control_socket_path(ipc::segment_name(options_.cell));
    for (;;) {
      auto reply = ipc::control_request(path, {{"verb", "net"}, {"args", json::object()}});
      const bool busy = reply.ok() && !reply.value().value("ok", false) && reply.value().contains("error") &&
                        reply.value()["error"].value("code", "") == "busy";
      if (!busy || std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return ask_cell(options_.cell, "net", json::object(), answer);
  }

  int connect() {
    json answer;
    if (int rc = ask_net(answer); rc != OK) return rc;
    try {
      tables_ = NetTables::from_json(answer);
    } catch (const json::exception& error) {
      err_ << "cellnet trace: cell '" << options_.cell
           << "' sent net tables this build cannot read: " << error.what() << "\n";
      return RUNTIME_FAULT;
    }
    auto segment = ipc::CellSegment::attach(ipc::segment_name(options_.cell), ipc::SegmentAccess::READ_ONLY);
    if (!segment) {
      const auto code = segment.error().code;
      err_ << "cellnet trace: " << segment.error().message << "\n";
      return code == ipc::ErrorCode::NO_SUCH_CELL || code == ipc::ErrorCode::STALE ? NO_CELL : RUNTIME_FAULT;
    }
    segment_ = std::make_unique<ipc::CellSegment>(std::move(segment.value()));
    // The answer's marking belongs to ring position `written` (taken on the engine thread, the ring's
    // writer). While the ring still holds the cell's first event, start there from the initial marking: the
    // whole run.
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
    if (answer.contains("held") && answer["held"].is_string()) held_ = answer["held"].get<std::string>();
    err_ << "trace: following cell " << options_.cell << " (net " << answer.at("net").value("name", "")
         << ") from event " << start_ << (start_ == 0 ? ", its start" : ", now") << "\n";
    return OK;
  }

  int open_outputs() {
    if (!options_.record.empty()) {
      record_.open(options_.record, std::ios::trunc);
      if (!record_) {
        err_ << "cellnet trace: cannot write record file '" << options_.record << "'\n";
        return REFUSED;
      }
      record_ << record_header(tables_, start_).dump() << "\n";
    }
    if (!options_.chrome.empty()) {
      chrome_file_.open(options_.chrome, std::ios::trunc);
      if (!chrome_file_) {
        err_ << "cellnet trace: cannot write Chrome trace file '" << options_.chrome << "'\n";
        return REFUSED;
      }
      chrome_.emplace(chrome_file_, tables_);
    }
    return OK;
  }

  int arm_breakpoints() {
    for (const auto& t : options_.breaks) {
      json result;
      if (int rc = ask_cell(options_.cell, "break", {{"transition", t}, {"on", true}}, result); rc != OK) {
        disarm_breakpoints();
        return rc;
      }
      armed_.push_back(t);
      err_ << "trace: breakpoint at " << t << " (the engine holds before it fires; Enter or `cellnet trace "
           << options_.cell << " --continue` continues)\n";
    }
    return OK;
  }

  void disarm_breakpoints() {
    for (const auto& t : armed_) {
      json result;
      ask_cell_quietly("break", {{"transition", t}, {"on", false}}, result);
    }
    armed_.clear();
  }

  bool ask_cell_quietly(const std::string& verb, const json& args, json& result) {
    // The cell may be gone already when the tracer leaves; that is no error worth a message.
    std::streambuf* saved = std::cerr.rdbuf(nullptr);
    const int rc = ask_cell(options_.cell, verb, args, result);
    std::cerr.rdbuf(saved);
    return rc == OK;
  }

  /// After a loss the marking is known again from the cell's answer at ring position `written` on.
  void ask_for_marking() {
    decoder_->forget_marking();
    json answer;
    if (!ask_cell_quietly("net", json::object(), answer)) return;
    resync_at_ = answer.at("trace").at("written").get<std::uint64_t>();
    resync_marking_ = answer.at("marking").get<std::vector<std::uint32_t>>();
  }

  /// A device names a sample the first time it sends it: the cell knows the name by now.
  void learn_sample_name(const ipc::TraceEvent& event) {
    if (event.kind != static_cast<std::uint32_t>(runtime::TraceKind::SAMPLE) ||
        event.subject < tables_.samples.size())
      return;
    // The cell names a sample before it writes its first event, so one question per id is enough; an id it
    // does not name (an older cell) is not asked about again at every event.
    if (!asked_samples_.insert(event.subject).second) return;
    json answer;
    if (ask_cell_quietly("net", json::object(), answer)) tables_.update_samples(answer);
  }

  /// After a reload the events name places and transitions of the new net: its tables are fetched.
  void follow_reload(json& reload) {
    json answer;
    if (!ask_cell_quietly("net", json::object(), answer)) return;  // the cell is gone: nothing more comes
    NetTables next;
    try {
      next = NetTables::from_json(answer);
    } catch (const json::exception& error) {
      err_ << "cellnet trace: the reloaded net's tables cannot be read: " << error.what() << "\n";
      return;
    }
    if (next.generation != reload.value("generation", std::uint64_t{0})) {
      err_ << "trace: the cell reloaded again (now generation " << next.generation
           << ") before the tracer read reload " << reload.value("generation", std::uint64_t{0})
           << "; events in between are named by the newer net\n";
    }
    // What `cellnet replay` needs to swap the same net in: its file and its signals.
    reload["net"] = {{"name", answer.at("net").value("name", "")},
                     {"file", answer.at("net").value("file", "")}};
    reload["signals"] = answer.at("signals");
    NetTables previous = std::move(tables_);
    tables_ = std::move(next);
    decoder_->follow_reload(previous);
    err_ << "trace: following net " << answer.at("net").value("name", "") << " (generation "
         << tables_.generation << ")\n";
  }

  void handle(const ipc::TraceEvent& event, std::uint64_t n) {
    if (resync_at_ && n >= *resync_at_) {
      decoder_->set_marking(std::move(resync_marking_));
      resync_at_.reset();
    }
    learn_sample_name(event);
    for (json& decoded : decoder_->decode(event, n)) {
      if (decoded["type"] == "reload") follow_reload(decoded);
      if (record_.is_open()) record_ << decoded.dump() << "\n";
      if (chrome_) chrome_->add(decoded);
      if (decoded["type"] == "break") {
        const bool held = decoded["state"] == "held";
        held_ = held ? decoded["transition"].get<std::string>() : std::string();
        if (held) err_ << "trace: engine held before " << held_ << "; press Enter to continue\n";
      }
      last_ns_ = std::max(last_ns_, decoded.value("time_ns", std::uint64_t{0}));
      if (!filter_.keeps(decoded, tables_)) continue;
      if (options_.json) {
        out_ << decoded.dump() << "\n";
      } else {
        out_ << event_line(decoded) << "\n";
      }
    }
  }

  void report_loss() {
    if (reader_->lost() == reported_lost_) return;
    const std::uint64_t count = reader_->lost() - reported_lost_;
    reported_lost_ = reader_->lost();
    const json line = {{"type", "lost"}, {"count", count}, {"total", reported_lost_}};
    if (record_.is_open()) record_ << line.dump() << "\n";
    ask_for_marking();
    if (options_.json) {
      out_ << line.dump() << "\n";
    } else {
      out_ << "LOST " << count << " events: the tracer fell behind the cell (" << reported_lost_
           << " lost in all)\n";
    }
  }

  /// Reads what there is; true when something was read.
  bool drain() {
    bool any = false;
    ipc::TraceEvent event;
    for (;;) {
      if (reader_->try_read(event) != ipc::TraceReadStatus::OK) break;
      report_loss();  // the loss happened before this event
      handle(event, reader_->next() - 1);
      any = true;
    }
    report_loss();
    return any;
  }

  /// Enter on stdin continues a held engine.
  void poll_stdin() {
    if (armed_.empty() || stdin_closed_) return;
    pollfd fd{STDIN_FILENO, POLLIN, 0};
    if (::poll(&fd, 1, 0) <= 0) return;
    char buffer[256];
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n <= 0) {
      stdin_closed_ = true;
      return;
    }
    if (held_.empty()) return;
    json result;
    if (ask_cell_quietly("continue", json::object(), result)) err_ << "trace: continued at " << held_ << "\n";
  }

  std::string follow() {
    auto next_check = std::chrono::steady_clock::now();
    for (;;) {
      if (drain()) continue;
      out_.flush();
      if (record_.is_open()) record_.flush();  // a record read while it is written (tail -f) is whole lines
      if (!out_) return "output closed";
      if (g_interrupted.load()) return "interrupted";
      poll_stdin();
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_check) {
        next_check = now + LIVENESS_PERIOD;
        if (ipc::lock_holder(segment_->fd(), 0) == 0) {
          drain();  // what the supervisor wrote before it went
          return "cell stopped";
        }
      }
      std::this_thread::sleep_for(IDLE_SLEEP);
    }
  }

  void finish(const std::string& reason) {
    disarm_breakpoints();
    if (chrome_) chrome_->finish(last_ns_);
    const json end = {
        {"type", "end"}, {"reason", reason}, {"events", reader_->read()}, {"lost", reader_->lost()}};
    if (record_.is_open()) {
      record_ << end.dump() << "\n";
      record_.flush();
    }
    if (options_.json) out_ << end.dump() << "\n";
    out_.flush();
    err_ << "trace: " << reason << "; " << reader_->read() << " events read, " << reader_->lost()
         << " lost\n";
  }

  const TraceOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  TraceFilter filter_{options_.device, options_.place};
  NetTables tables_;
  std::set<std::uint32_t> asked_samples_;  ///< sample ids whose name was asked for
  std::unique_ptr<ipc::CellSegment> segment_;
  std::optional<TraceDecoder> decoder_;
  std::optional<ipc::CellTraceReader> reader_;
  std::uint64_t start_ = 0;
  std::uint64_t reported_lost_ = 0;
  std::uint64_t last_ns_ = 0;
  std::ofstream record_;
  std::ofstream chrome_file_;
  std::optional<ChromeTraceWriter> chrome_;
  std::vector<std::string> armed_;
  std::string held_;
  bool stdin_closed_ = false;
  std::optional<std::uint64_t> resync_at_;  ///< after a loss: where the marking below holds
  std::vector<std::uint32_t> resync_marking_;
};

}  // namespace

int run_tracer(const TraceOptions& options, std::ostream& out, std::ostream& err) {
  if (ipc::segment_name(options.cell).empty()) {
    err << "cellnet trace: '" << options.cell << "' is not a cell name (letters, digits, '_' and '-')\n";
    return USAGE;
  }
  g_interrupted.store(false);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  std::signal(SIGPIPE, SIG_IGN);
  Tracer tracer(options, out, err);
  return tracer.run();
}

}  // namespace cellnet::cli
