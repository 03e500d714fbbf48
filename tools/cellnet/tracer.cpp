// SPDX-License-Identifier: Apache-2.0
#include "tracer.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

#include "cell_client.hpp"
#include "cellnet/ipc/names.hpp"
#include "chrome_trace.hpp"
#include "cli.hpp"
#include "trace_follower.hpp"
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

/// One tracing session: the follower, the outputs.
class Tracer {
 public:
  Tracer(const TraceOptions& options, std::ostream& out, std::ostream& err)
      : options_(options), out_(out), err_(err), follower_(options.cell, "trace", err) {}

  int run() {
    if (int rc = follower_.connect(); rc != OK) return rc;
    held_ = follower_.held_at_connect();
    err_ << "trace: following cell " << options_.cell << " (net " << follower_.net_answer().at("net").value("name", "")
         << ") from event " << follower_.start() << (follower_.start() == 0 ? ", its start" : ", now") << "\n";
    if (int rc = open_outputs(); rc != OK) return rc;
    if (int rc = arm_breakpoints(); rc != OK) return rc;
    const std::string reason = follow();
    finish(reason);
    return OK;
  }

 private:
  int open_outputs() {
    if (!options_.record.empty()) {
      record_.open(options_.record, std::ios::trunc);
      if (!record_) {
        err_ << "cellnet trace: cannot write record file '" << options_.record << "'\n";
        return REFUSED;
      }
      record_ << record_header(follower_.tables(), follower_.start()).dump() << "\n";
    }
    if (!options_.chrome.empty()) {
      chrome_file_.open(options_.chrome, std::ios::trunc);
      if (!chrome_file_) {
        err_ << "cellnet trace: cannot write Chrome trace file '" << options_.chrome << "'\n";
        return REFUSED;
      }
      chrome_.emplace(chrome_file_, follower_.tables());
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

  void report_loss(const json& line) {
    if (record_.is_open()) record_ << line.dump() << "\n";
    if (options_.json) {
      out_ << line.dump() << "\n";
    } else {
      out_ << "LOST " << line["count"] << " events: the tracer fell behind the cell (" << line["total"]
           << " lost in all)\n";
    }
  }

  void handle(json& decoded) {
    if (decoded["type"] == "lost") return report_loss(decoded);
    if (record_.is_open()) record_ << decoded.dump() << "\n";
    if (chrome_) chrome_->add(decoded);
    if (decoded["type"] == "break") {
      const bool held = decoded["state"] == "held";
      held_ = held ? decoded["transition"].get<std::string>() : std::string();
      if (held) err_ << "trace: engine held before " << held_ << "; press Enter to continue\n";
    }
    last_ns_ = std::max(last_ns_, decoded.value("time_ns", std::uint64_t{0}));
    if (!filter_.keeps(decoded, follower_.tables())) return;
    if (options_.json) {
      out_ << decoded.dump() << "\n";
    } else {
      out_ << event_line(decoded) << "\n";
    }
  }

  bool drain() {
    return follower_.drain([this](json& decoded) { handle(decoded); });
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
        if (!follower_.cell_alive()) {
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
        {"type", "end"}, {"reason", reason}, {"events", follower_.read()}, {"lost", follower_.lost()}};
    if (record_.is_open()) {
      record_ << end.dump() << "\n";
      record_.flush();
    }
    if (options_.json) out_ << end.dump() << "\n";
    out_.flush();
    err_ << "trace: " << reason << "; " << follower_.read() << " events read, " << follower_.lost()
         << " lost\n";
  }

  const TraceOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  TraceFollower follower_;
  TraceFilter filter_{options_.device, options_.place};
  std::uint64_t last_ns_ = 0;
  std::ofstream record_;
  std::ofstream chrome_file_;
  std::optional<ChromeTraceWriter> chrome_;
  std::vector<std::string> armed_;
  std::string held_;
  bool stdin_closed_ = false;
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
