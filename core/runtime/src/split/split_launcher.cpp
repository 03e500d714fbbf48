// SPDX-License-Identifier: Apache-2.0
// `cellnet run CELL.yaml --split-by controller`: one supervisor process per controller of the cell's net,
// joined by gate messages (paper Fig. 10, 11); this process makes what they share, starts them and sees them
// idle.
#include "split/split_launcher.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <thread>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/base/suggest.hpp"
#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/identity.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "device/child_process.hpp"
#include "device/run_objects.hpp"
#include "split/fresh_parts.hpp"
#include "split/part.hpp"
#include "split/split_reload.hpp"
#include "split/split_segment.hpp"
#include "supervisor/control_access.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

constexpr auto POLL_PERIOD = std::chrono::milliseconds(100);
constexpr auto PART_STOP_LIMIT = std::chrono::seconds(20);

/// One controller's supervisor process.
struct PartProcess {
  std::string controller;
  std::string cell;  ///< CELL.CONTROLLER
  pid_t pid = -1;
  std::optional<int> exit_code;
};

/// What the parts answered about idleness: every one idle, and the gate messages they sent and received.
struct Census {
  bool all_idle = true;
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  bool operator==(const Census&) const = default;
};

/// Sends one request to a controller's control socket.
ipc::Result<json> ask_part(const PartProcess& part, const std::string& verb, const json& args) {
  return ipc::control_request(ipc::control_socket_path(ipc::segment_name(part.cell)),
                              {{"verb", verb}, {"args", args}});
}

std::optional<Census> take_census(const std::vector<PartProcess>& parts) {
  Census census;
  for (const auto& p : parts) {
    auto answer = ask_part(p, "status", json::object());
    if (!answer || !answer.value().value("ok", false)) return std::nullopt;  // not up yet, or stopping
    const json& split = answer.value()["result"]["split"];
    if (!split.is_object()) return std::nullopt;
    census.all_idle = census.all_idle && split.value("idle", false);
    census.sent += split.value("gates_sent", std::uint64_t{0});
    census.received += split.value("gates_received", std::uint64_t{0});
  }
  return census;
}

class SplitLauncher {
 public:
  SplitLauncher(const CellConfig& config, const RunOptions& options,
                const std::vector<std::string>& part_args, const ExitStatusReader& read_exit,
                std::ostream& log, std::ostream& err)
      : config_(config),
        options_(options),
        part_args_(part_args),
        read_exit_(read_exit),
        log_(log),
        err_(err) {}

  Outcome run() {
    const auto split = load_split(config_, err_);
    if (!split) return Outcome::REFUSED;
    const SplitPlan& plan = split->plan;
    if (!fresh_parts_fit(plan)) return Outcome::REFUSED;
    running_.config = &config_;
    running_.plan = plan;
    running_.identity = NetIdentity{split->net.name, config_.net, net::content_hash(split->net), 0};
    for (const auto& t : split->net.transitions) transitions_.push_back(t.id);
    if (!make_shared_state(plan, *compile(split->net))) return Outcome::REFUSED;
    started_ = std::chrono::steady_clock::now();
    log_ << "split cell '" << config_.cell << "' into " << plan.parts.size() << " controllers, "
         << plan.links.size() << " gates between them"
         << (config_.split.transport == GateTransportKind::DDS
                 ? " over DDS (domain " + std::to_string(config_.split.dds_domain) + ")"
                 : std::string())
         << ":\n";
    log_resume(plan);
    for (const auto& p : plan.parts) {
      std::string devices;
      for (const auto& d : p.devices) devices += (devices.empty() ? "" : ", ") + d;
      log_ << "  " << p.controller << ": cell " << part_cell_name(config_.cell, p.controller)
           << ", devices: " << (devices.empty() ? "none" : devices)
           << (config_.journal.empty() ? "" : ", journal " + part_journal_path(config_.journal, p.controller))
           << "\n";
    }
    log_.flush();
    ::setenv(SPLIT_LAUNCHER_ENV, std::to_string(::getpid()).c_str(), 1);  // its parts know they have a launcher
    for (const auto& p : plan.parts) {
      if (!start_part(p.controller)) {
        stop_parts();
        remove_shared_state();
        return Outcome::FAULT;
      }
    }
    if (!serve_control()) {
      stop_parts();
      remove_shared_state();
      return Outcome::FAULT;
    }
    const Outcome outcome = supervise();
    if (server_) server_->stop();
    remove_shared_state();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    log_ << "summary: split cell " << config_.cell << ", " << parts_.size() << " controllers, exit codes:";
    for (const auto& p : parts_) log_ << " " << p.controller << " " << (p.exit_code ? *p.exit_code : -1);
    log_ << ", wall time " << std::fixed << std::setprecision(2) << wall << " s\n";
    return outcome;
  }

 private:
  /// With `--resume-or-fresh`, the controllers without a journal start fresh only where the others' journals show
  /// nothing of them (fresh_part_conflicts).
  bool fresh_parts_fit(const SplitPlan& plan) {
    if (!options_.resume || options_.fresh_parts.empty()) return true;
    const auto conflicts = fresh_part_conflicts(config_, plan, options_.fresh_parts);
    for (const auto& c : conflicts) err_ << c << "\n";
    return conflicts.empty();
  }

  [[nodiscard]] bool starts_fresh(const std::string& controller) const {
    return std::find(options_.fresh_parts.begin(), options_.fresh_parts.end(), controller) !=
           options_.fresh_parts.end();
  }

  void log_resume(const SplitPlan& plan) {
    if (!options_.resume) return;
    if (options_.fresh_parts.empty()) {
      log_ << "resuming every controller from its own journal\n";
      return;
    }
    std::string resumed;
    std::string fresh;
    for (const auto& p : plan.parts) {
      std::string& list = starts_fresh(p.controller) ? fresh : resumed;
      list += (list.empty() ? "" : ", ") + p.controller;
    }
    log_ << "resuming from their own journals: " << resumed << "; starting fresh (no journal): " << fresh << "\n";
  }

  /// The cell's own segment (its shared variables, every device's endpoint numbered as in the whole cell),
  /// the gate board (over shared memory), and a fresh simulated world (a resume keeps the one there is).
  bool make_shared_state(const SplitPlan& plan, const net::CompiledNet& whole) {
    auto segment = make_split_segment(config_, whole, options_.resume, err_);
    if (!segment) return false;
    segment_.emplace(std::move(*segment));
    if (config_.split.transport == GateTransportKind::SHM) {
      if (auto board = ipc::ShmGateTransport::create_board(config_.cell, plan.parts.size()); !board) {
        err_ << base::format_compiler_style({{config_.file}, "cell '" + config_.cell + "': " + board.error().message})
             << "\n";
        return false;
      }
    }
    // A resume keeps the world where the parts left it; every part goes on from its own journal.
    if (!options_.resume) remove_run_objects(config_.cell);
    return true;
  }

  /// The split cell's own control socket: an operator's signal (`estop=1` above all) and ack reach every
  /// controller, `stop` stops them all; `status` points at the controllers, each a cell of its own.
  bool serve_control() {
    auto server = ipc::ControlServer::start(ipc::control_socket_path(segment_->name()), control_access(config_));
    if (!server) {
      err_ << base::format_compiler_style({{config_.file}, "control socket: " + server.error().message}) << "\n";
      return false;
    }
    server_ = std::move(server.value());
    server_->register_verb("signal", [this](const json& args) { return broadcast("signal", args); });
    server_->register_verb("ack", [this](const json& args) { return broadcast("ack", args); });
    server_->register_verb("choose", [this](const json& args) { return choose(args); });
    // A controller raised an unhandled alarm: the loop below has the others stop their devices.
    server_->register_verb("stop_cell", [this](const json& args) {
      std::lock_guard lock(stops_mutex_);
      stops_.push_back({args.value("alarm", ""), args.value("controller", "")});
      return json{{"stopping", config_.cell}};
    });
    server_->register_verb("stop", [this](const json&) {
      stop_requests().stop.store(true);
      return json{{"stopping", config_.cell}, {"pid", getpid()}};
    });
    server_->register_verb("identify", [this](const json&) { return identify(); });
    // The whole split cell's net, every controller's part swapped at one point (split_reload.hpp).
    server_->register_verb("reload", [this](const json& args) {
      reloading_.store(true);
      struct Done {
        std::atomic<bool>& flag;
        ~Done() { flag.store(false); }
      } done{reloading_};
      return reload_split_cell(running_, args, log_);
    });
    server_->register_verb("status", [this](const json&) -> json {
      std::string cells;
      for (const auto& p : parts_) cells += (cells.empty() ? "" : ", ") + p.cell;
      throw ipc::ControlError(
          "split", "cell '" + config_.cell + "' runs split by controller; ask one of them: " + cells);
    });
    return true;
  }

  /// `identify` (for `cellnet list`): the launcher and the controllers it started, read on the server's thread
  /// (what it reads is fixed once the parts are started, before the server is).
  json identify() const {
    json parts = json::array();
    for (const auto& p : parts_) parts.push_back(p.cell);
    return {{"cell", config_.cell},
            {"pid", getpid()},
            {"config", config_.file},
            {"net",
             {{"name", running_.identity.name},
              {"file", running_.identity.file},
              {"generation", running_.identity.generation}}},
            {"uptime_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count()},
            {"part_of", nullptr},
            {"parts", parts}};
  }

  /// Sends a verb to every controller; the answers of those that took it, or the refusals when none did.
  json broadcast(const std::string& verb, const json& args) {
    json took = json::array();
    std::string refusals;
    std::string code = "refused";
    for (const auto& p : parts_) {
      auto answer = ask_part(p, verb, args);
      if (answer && answer.value().value("ok", false)) {
        took.push_back({{"controller", p.controller}, {"result", answer.value()["result"]}});
        continue;
      }
      const json error = answer ? answer.value().value("error", json::object()) : json::object();
      if (answer) code = error.value("code", code);
      refusals += (refusals.empty() ? "" : "; ") + p.controller + ": " +
                  (answer ? error.value("message", std::string("refused")) : answer.error().message);
    }
    if (took.empty()) throw ipc::ControlError(code, refusals);
    return {{"controllers", took}};
  }

  /// The upper level's choice reaches the controller whose part holds the conflict: the first that takes it.
  json choose(const json& args) {
    std::string refusals;
    bool known = false;
    for (const auto& p : parts_) {
      auto answer = ask_part(p, "choose", args);
      if (answer && answer.value().value("ok", false)) {
        return {{"controller", p.controller}, {"result", answer.value()["result"]}};
      }
      const json error = answer ? answer.value().value("error", json::object()) : json::object();
      if (error.value("code", "") == "no_such_transition") continue;
      known = known || error.value("code", "") == "not_pending";
      refusals += (refusals.empty() ? "" : "; ") + p.controller + ": " +
                  (answer ? error.value("message", std::string("refused")) : answer.error().message);
    }
    if (!known && refusals.empty()) {
      const std::string name = args.value("transition", "");
      throw ipc::ControlError("no_such_transition", "split cell '" + config_.cell + "' has no transition '" + name +
                                                        "'" + base::did_you_mean(name, transitions_));
    }
    throw ipc::ControlError(known ? "not_pending" : "refused", refusals);
  }

  /// Has every controller but the one that raised it stop its devices and hold, for each unhandled alarm reported.
  void pass_on_stops() {
    std::vector<std::pair<std::string, std::string>> stops;
    {
      std::lock_guard lock(stops_mutex_);
      std::swap(stops, stops_);
    }
    for (const auto& [alarm, controller] : stops) {
      log_ << "controller " << controller << " raised unhandled alarm " << alarm
           << ": every controller's devices told to stop\n";
      for (const auto& p : parts_) {
        if (p.exit_code || p.controller == controller) continue;
        if (auto answer = ask_part(p, "stop_devices", {{"alarm", alarm}, {"controller", controller}});
            !answer || !answer.value().value("ok", false)) {
          log_ << "controller " << p.controller << " did not take the stop"
               << (answer ? "" : ": " + answer.error().message) << "\n";
        }
      }
    }
  }

  void remove_shared_state() {
    ipc::ShmGateTransport::remove_board(config_.cell);
    segment_.reset();
  }

  bool start_part(const std::string& controller) {
    std::vector<std::string> args = part_args_;
    args.insert(args.begin(), options_.device_program);
    args.push_back("--part");
    args.push_back(controller);
    // Each part resumes from its own journal (part_journal_path); one with none starts fresh (--resume-or-fresh).
    if (options_.resume && !starts_fresh(controller)) {
      args.emplace_back("--resume");
      if (options_.resume_intact) args.emplace_back("--resume-intact");
    }
    std::string error;
    const pid_t pid = spawn_child(args, error);
    if (pid < 0) {
      err_ << "cell '" << config_.cell << "': " << error << "\n";
      return false;
    }
    parts_.push_back({controller, part_cell_name(config_.cell, controller), pid, std::nullopt});
    running_.part_cells.push_back(parts_.back().cell);
    return true;
  }

  /// Reaps parts that ended; true when one ended with a failure (the others are then stopped).
  bool reap() {
    bool failed = false;
    for (auto& p : parts_) {
      if (p.exit_code) continue;
      p.exit_code = try_reap(p.pid);
      if (!p.exit_code) continue;
      failed = failed || read_exit_(*p.exit_code) != Outcome::OK;
      log_ << "controller " << p.controller << " (process " << p.pid << ") exited with status "
           << *p.exit_code << "\n";
    }
    return failed;
  }

  Outcome supervise() {
    std::optional<Census> last;
    for (;;) {
      std::this_thread::sleep_for(POLL_PERIOD);
      pass_on_stops();
      if (reap()) {
        // A controller that ended on an unhandled alarm asked for the stop before it ended.
        pass_on_stops();
        break;
      }
      if (std::all_of(parts_.begin(), parts_.end(),
                      [](const PartProcess& p) { return p.exit_code.has_value(); }))
        break;
      if (stop_requests().stop.load()) {
        log_ << "stopping on request\n";
        break;
      }
      if (stop_requests().estop.exchange(false)) {
        for (const auto& p : parts_) {
          if (!p.exit_code) kill(p.pid, SIGUSR1);
        }
      }
      if (!options_.until_idle) continue;
      // A reload holds every part, which looks idle: not the end of the run.
      if (reloading_.load()) {
        last.reset();
        continue;
      }
      // Idle twice in a row with the same counts, and every sent message received: nothing left to happen.
      const auto census = take_census(parts_);
      if (census && census->all_idle && census->sent == census->received && last && *census == *last &&
          !reloading_.load()) {
        log_ << "every controller is idle and no gate message is in flight (" << census->sent
             << " exchanged)\n";
        break;
      }
      last = census;
    }
    stop_parts();
    // A part that refused its input makes a refusal, one that failed otherwise (or never ended) a fault.
    Outcome worst = Outcome::OK;
    for (const auto& p : parts_)
      worst = worse(worst, p.exit_code ? read_exit_(*p.exit_code) : Outcome::FAULT);
    return worst;
  }

  void stop_parts() {
    for (const auto& p : parts_) {
      if (!p.exit_code) kill(p.pid, SIGTERM);
    }
    const auto deadline = std::chrono::steady_clock::now() + PART_STOP_LIMIT;
    while (std::chrono::steady_clock::now() < deadline &&
           !std::all_of(parts_.begin(), parts_.end(),
                        [](const PartProcess& p) { return p.exit_code.has_value(); })) {
      reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& p : parts_) {
      if (p.exit_code) continue;
      p.exit_code = kill_and_reap(p.pid);
      log_ << "controller " << p.controller << " did not stop within " << PART_STOP_LIMIT.count()
           << " s: killed\n";
    }
  }

  const CellConfig& config_;
  const RunOptions& options_;
  const std::vector<std::string>& part_args_;
  const ExitStatusReader& read_exit_;
  std::ostream& log_;
  std::ostream& err_;
  std::optional<ipc::CellSegment> segment_;
  std::unique_ptr<ipc::ControlServer> server_;
  std::vector<PartProcess> parts_;
  std::vector<std::string> transitions_;  ///< the whole net's, for a did-you-mean
  std::mutex stops_mutex_;
  std::vector<std::pair<std::string, std::string>> stops_;  ///< (alarm, controller) not yet passed on
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  RunningSplit running_;  ///< the net the parts run and its split; changed by a reload (server thread)
  std::atomic<bool> reloading_{false};
};

}  // namespace

Outcome launch_split_cell(const CellConfig& config, const RunOptions& options,
                          const std::vector<std::string>& part_args, const ExitStatusReader& read_exit,
                          std::ostream& log, std::ostream& err) {
  CellConfig resumed = config;  // a resume after a reload runs the reloaded net
  if (!load_split_to_resume(resumed, "", options.resume, log, err)) return Outcome::REFUSED;
  if (!options.fresh_parts.empty() && resumed.net != config.net) {
    // A fresh part loads the configuration's net, not the one the others' journals were reloaded to.
    err << base::format_compiler_style({{config.file}, "the part journals were written for net " + resumed.net +
                                                       " (reloaded on-line), which a controller without a journal "
                                                       "would not run; resume each part with --part, or start "
                                                       "afresh"})
        << "\n";
    return Outcome::REFUSED;
  }
  return SplitLauncher(resumed, options, part_args, read_exit, log, err).run();
}

}  // namespace cellnet::runtime::detail
