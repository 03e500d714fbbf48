// The supervisor: loads a cell, hosts its devices, runs the engine, serves the control socket.
#include "cellnet/runtime/run.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <bit>
#include <algorithm>
#include <cassert>
#include <chrono>
#include <filesystem>
#include <future>
#include <iomanip>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <queue>
#include <sstream>
#include <thread>
#include <utility>

#include "cellnet/engine/engine.hpp"
#include "cellnet/base/hash.hpp"
#include "cellnet/runtime/hot_reload.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/runtime/journal_reader.hpp"
#include "cellnet/runtime/journal_writer.hpp"
#include "cellnet/runtime/trace_events.hpp"
#include "supervisor/cell_variables.hpp"
#include "device/device_host.hpp"
#include "supervisor/device_reports.hpp"
#include "split/gate_exchange.hpp"
#include "supervisor/last_command.hpp"
#include "supervisor/live_ops.hpp"
#include "trace/lttng_trace.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/sim/world.hpp"

namespace cellnet::runtime {
namespace {

using nlohmann::json;

StopRequests g_requests;

// A full ring is back-pressure: the pause before pushing again.
constexpr auto BACK_PRESSURE_PAUSE = std::chrono::microseconds(500);
// Peers are checked (attach requests, lost processes, heartbeats) at least this often; the engine's wait on its
// doorbell never sleeps past it, which also bounds how late it sees a stop request from a signal handler.
constexpr auto PEER_CHECK_PERIOD = std::chrono::milliseconds(10);
constexpr auto CONTROL_ANSWER_LIMIT = std::chrono::milliseconds(1500);
// A reload's swap waits longer for the engine thread (the client waits a minute); if even that passes, the
// swap is called off, so the client is never told "busy" about a net that then goes live.
constexpr auto RELOAD_SWAP_LIMIT = std::chrono::milliseconds(20000);
// A full gate ring is retried this often.
constexpr auto GATE_RETRY_PERIOD = std::chrono::milliseconds(1);

/// What a supervisor running one controller's part of a split cell knows beyond its part's configuration.
struct PartContext {
  SplitPlan plan;
  std::size_t me = 0;
  std::string cell;  ///< the whole cell's name (the world's, the shared variables' segment)
  std::shared_ptr<const net::CompiledNet> whole;  ///< the undecomposed net: shared variables and their handovers
  /// Every device of the whole cell, in its order: mirror places name some that other parts host, and a
  /// device's index here is its id for the shared variables, which no two parts' devices share.
  std::vector<DeviceConfig> cell_devices;
  std::optional<ipc::CellSegment> shared;    ///< the cell's own segment, made by the launcher: the variables
  pid_t launcher = 0;                        ///< the split launcher, this process's parent
};

class Supervisor final : public engine::EngineObserver {
 public:
  /// `part`: when set, this supervisor runs one controller's part of a split cell (config is the part's).
  Supervisor(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err,
             PartContext* part = nullptr)
      : config_(config), options_(options), log_(log), err_(err), clock_(config.time_scale), part_(part) {}

  ~Supervisor() override {
    if (server_) server_->stop();
    stop_devices();
  }

  int run() {
    if (!load()) return 1;
    if (!start_devices()) return 3;
    return loop();
  }

  void on_fire(const engine::FiringEvent& e) override {
    trace(TraceKind::FIRE, e.transition, {e.seq});
    hand_over_variables(e.transition);
    // Autostart is one start command, not a held switch: once a transition gated by `start` has fired it is
    // lowered again, so a net that returns to waiting for `start` (the carrying task) waits.
    for (const auto& g : net_->permissive[e.transition]) {
      if (autostart_signal_ >= 0 && g.kind == net::GateKind::SIGNAL && g.index == autostart_signal_) lower_autostart_ = true;
    }
    if (journal_) journal_fired(e.transition);
    detail::lttng_fire(config_.cell, net_->transition_ids[e.transition], e.seq);
  }

  void on_hold(const engine::HoldEvent& e) override {
    trace(TraceKind::HOLD, e.transition, {e.held ? 1U : 0U});
    log_ << stamp() << (e.held ? "BREAK: held before " : "BREAK: continued at ") << net_->transition_ids[e.transition]
         << "\n";
  }

  void on_command(const engine::CommandEvent& e) override {
    const net::ActionBinding& action = net_->actions[e.action];
    const std::size_t device = device_of_action_[e.action];
    if (options_.log_commands) {
      log_ << stamp() << "command " << e.command_seq << " to " << action.device << ": " << action.command << " (place "
           << net_->place_ids[e.place] << ")\n";
    }
    commands_[e.command_seq] = Running{e.place, device, e.command_seq};
    ++commands_per_device_[action.device];
    trace(TraceKind::COMMAND, e.place, {e.command_seq, device});
    detail::lttng_command(config_.cell, net_->place_ids[e.place], action.device, action.command, e.command_seq);
    // Write-ahead: a command no journal knows of never reaches a device, so a resume never sends one twice.
    if (journal_) journal_->command_sent(e.place, e.command_seq, action.device, engine_->state());
    send_command(device, e.command_seq, e.place);
  }

  void on_signal(const engine::SignalEvent& e) override {
    trace(TraceKind::SIGNAL, e.signal, {e.value ? 1U : 0U});
    journal_dirty_ = true;
  }

  void on_alarm(const engine::AlarmEvent& e) override {
    ++alarms_;
    journal_dirty_ = true;
    trace(TraceKind::ALARM, e.signal, {e.place});
    const std::string& name = net_->signals[e.signal].name;
    const bool handled = !net_->signal_touches[e.signal].empty();
    // report_end() raises a failed:PLACE through the engine, which calls back here: its message is the device's.
    std::string& message = alarm_messages_[name];
    message = ending_message_;
    log_ << stamp() << "ALARM " << name << " (place " << net_->place_ids[e.place]
         << (message.empty() ? "" : ", reason: " + message) << ")"
         << (handled ? "" : ": no transition of the net handles it") << "\n";
    if (!handled) unhandled_alarms_.push_back(name);
    // Paper Fig. 19: once the net handles an alarm, every active controller is told to stop.
    stop_all_motion();
  }

 private:
  /// A device of the cell: hosted on a thread of ours, or in its own `cellnet device` process.
  struct DeviceSlot {
    std::string name;
    ipc::EndpointId endpoint = 0;
    DeviceMode mode = DeviceMode::IN_PROCESS;
    std::string plugin;  ///< resolved path
    std::map<std::string, std::string> params;
    std::unique_ptr<detail::DeviceHost> host;  ///< in-process only
    pid_t pid = -1;                            ///< process only, -1 when not running
    bool adopted = false;  ///< a process that outlived the supervisor before us: not our child
    bool answered = true;  ///< it told us the state of its last command since it attached
    std::chrono::steady_clock::time_point respawn_at{};
    ipc::EndpointCounters counted;  ///< its counters as last logged
  };

  struct Running {
    net::PlaceId place;
    std::size_t device;
    std::uint64_t seq;
    bool unconfirmed = false;  ///< restored from the journal: its device has not said yet what became of it
  };

  std::string stamp() const {
    std::ostringstream out;
    out << std::fixed << std::setprecision(3) << std::setw(9) << clock_.now() << "  ";
    if (part_) out << "[" << part_->plan.parts[part_->me].controller << "] ";  // the controllers share one log
    return out.str();
  }

  void trace(TraceKind kind, std::uint32_t subject, std::initializer_list<std::uint64_t> values) {
    if (!options_.trace_ring) return;
    ipc::TraceEvent event;
    event.time_ns = ipc::monotonic_ns();
    event.kind = static_cast<std::uint32_t>(kind);
    event.subject = subject;
    std::size_t i = 0;
    for (auto v : values) event.values[i++] = v;
    segment_->layout().trace.write(event);
  }

  /// A command's end in the trace: its message first, in STATUS_TEXT events of its seq (a tracer puts them
  /// together and names them in the STATUS event that follows), then the STATUS event.
  void trace_status(net::PlaceId place, std::uint64_t seq, bool done, std::string_view message) {
    if (!options_.trace_ring) return;
    message = ipc::status_message_prefix(message);
    constexpr std::size_t chunk = STATUS_TEXT_BYTES;
    for (std::size_t offset = 0; offset < message.size(); offset += chunk) {
      ipc::TraceEvent event;
      event.time_ns = ipc::monotonic_ns();
      event.kind = static_cast<std::uint32_t>(TraceKind::STATUS_TEXT);
      event.subject = static_cast<std::uint32_t>(offset);
      event.values[0] = seq;
      const std::string_view part = message.substr(offset, chunk);
      std::memcpy(&event.values[1], part.data(), part.size());
      segment_->layout().trace.write(event);
    }
    trace(TraceKind::STATUS, place, {seq, done ? 1U : 2U});
  }

  /// A running command ended, as its device said or because it can no longer say: traced, reported to the
  /// engine, its message kept for the alarm a failure raises. The caller forgets the command.
  void report_end(const Running& running, bool done, std::string_view message) {
    trace_status(running.place, running.seq, done, message);
    ending_message_.assign(message);
    engine_->report_status(running.place, done ? engine::CommandStatus::DONE : engine::CommandStatus::FAILED, running.seq);
    ending_message_.clear();
    journal_dirty_ = true;
  }

  bool load() {
    // A net reloaded on-line started the journal anew with its own file: a resume runs that net.
    std::string net_file = config_.net;
    if (options_.resume && !config_.journal.empty()) {
      const std::string journaled = journal_net_file(config_.journal);
      if (!journaled.empty() && journaled != config_.net) {
        log_ << stamp() << "resuming net " << journaled << ", the one the journal was written for (reloaded on-line), "
             << "not the configuration's " << config_.net << "\n";
        net_file = journaled;
      }
    }
    if (part_) {
      const net::Net& mine = part_->plan.parts[part_->me].net;
      net_ = compile(mine);
      identity_ = NetIdentity{net_->name, net_file, net::content_hash(mine), 0};
    } else {
      auto loaded = net::load_net(net_file);
      if (!loaded.ok()) {
        err_ << loaded.diagnostics.to_string();
        return false;
      }
      net_ = compile(*loaded.net);
      identity_ = NetIdentity{net_->name, net_file, net::content_hash(*loaded.net), 0};
    }
    bind_actions();
    bool ok = true;
    // A part's mirror places keep the actions of devices other controllers host.
    for (const auto& line : detail::unknown_devices(*net_, config_.cell, device_names())) {
      err_ << line << "\n";
      ok = false;
    }
    if (config_.devices.size() > ipc::max_endpoints) {
      err_ << config_.file << ": " << config_.devices.size() << " devices; a cell serves at most "
           << ipc::max_endpoints << "\n";
      ok = false;
    }
    for (const auto& d : detail::unknown_writers(*net_, config_.devices, config_.cell)) {
      err_ << base::format(d) << "\n";
      ok = false;
    }
    if (!ok) return false;
    if (options_.resume && !read_journal_for_resume()) return false;
    const unsigned mode = static_cast<unsigned>(std::stoul(config_.segment_mode, nullptr, 8));
    auto segment = ipc::CellSegment::create({ipc::segment_name(config_.cell), config_.cell, mode, options_.resume});
    if (!segment) {
      err_ << config_.file << ": cell '" << config_.cell << "': " << segment.error().message << "\n";
      return false;
    }
    segment_ = std::make_unique<ipc::CellSegment>(std::move(segment.value()));
    // A fresh start begins with a fresh simulated world; a resume keeps the parts where they are.
    // (A split cell's launcher does it once for all its controllers.)
    if (!options_.resume && !part_) sim::remove_world(config_.cell);
    if (!segment_->origin_note().empty()) log_ << stamp() << segment_->origin_note() << "\n";
    if (!define_variables()) return false;
    for (std::size_t i = 0; i < config_.devices.size(); ++i) {
      const DeviceConfig& d = config_.devices[i];
      auto where = plugin::resolve_plugin(d.plugin, std::filesystem::path(config_.file).parent_path().string(),
                                          config_.plugin_dirs);
      if (!where.error.empty()) {
        err_ << base::format(base::Diagnostic{d.where, "device '" + d.name + "': " + where.error}) << "\n";
        return false;
      }
      auto library = plugin::open_plugin(where.path);
      if (!library.library) {
        err_ << base::format(base::Diagnostic{d.where, "device '" + d.name + "': " + library.error}) << "\n";
        return false;
      }
      // Against the table the plugin declares, before any device is made: the keys still have their lines.
      const auto problems = plugin::check_device_params(*library.library, d.params);
      for (const auto& problem : problems) {
        const auto key = d.param_where.find(problem.key);
        err_ << base::format(base::Diagnostic{key == d.param_where.end() ? d.where : key->second,
                                  "device '" + d.name + "': " + problem.message}) << "\n";
      }
      if (!problems.empty()) return false;
      DeviceSlot slot;
      slot.name = d.name;
      slot.endpoint = static_cast<ipc::EndpointId>(i);
      slot.mode = d.mode;
      slot.plugin = where.path;
      slot.params = d.params;
      for (const auto& [k, v] : config_.world) slot.params.emplace("world." + k, v);
      slot.params.emplace("backend", d.backend);
      // Every device may need these: the world's name, and the folder its relative files are named from.
      slot.params.emplace("cell", part_ ? part_->cell : config_.cell);
      slot.params.emplace("config_dir", std::filesystem::absolute(config_.file).parent_path().string());
      if (d.mode == DeviceMode::PROCESS) {
        // Checked here so a bad plugin stops the cell before anything starts; the device process opens its own.
        if (options_.device_program.empty()) {
          err_ << base::format(base::Diagnostic{d.where, "device '" + d.name + "': mode `process` needs the cellnet program"}) << "\n";
          return false;
        }
      } else {
        slot.host = std::make_unique<detail::DeviceHost>(d.name, std::move(library.library), slot.params, *segment_,
                                                         slot.endpoint, clock_, config_.limits.step_period_s);
        if (part_) slot.host->use_variables(variables(), holder_id(d.name));
        if (auto error = slot.host->configure(); !error.empty()) {
          err_ << base::format(base::Diagnostic{d.where, error}) << "\n";
          return false;
        }
      }
      devices_.push_back(std::move(slot));
    }
    engine_ = std::make_unique<engine::Engine>(net_);
    if (resumed_) restore_from_journal();
    engine_->add_observer(this);
    if (!config_.journal.empty() && !open_journal()) return false;
    monitor_ = std::make_unique<ipc::PeerMonitor>(
        *segment_, std::chrono::milliseconds(static_cast<std::int64_t>(config_.limits.heartbeat_s * 1000)));
    auto server = ipc::ControlServer::start(ipc::control_socket_path(segment_->name()), mode);
    if (!server) {
      err_ << config_.file << ": control socket: " << server.error().message << "\n";
      return false;
    }
    server_ = std::move(server.value());
    register_verbs();
    return !part_ || connect_gates();
  }

  /// A part's end of the gate exchange with the other controllers of its cell.
  bool connect_gates() {
    std::vector<std::string> controllers;
    for (const auto& p : part_->plan.parts) controllers.push_back(p.controller);
    auto transport = ipc::ShmGateTransport::open(part_->cell, controllers, part_->me);
    if (!transport) {
      err_ << config_.file << ": cell '" << part_->cell << "': " << transport.error().message << "\n";
      return false;
    }
    gates_ = std::make_unique<detail::GateExchange>(part_->plan, part_->me, *net_, std::move(transport.value()));
    return true;
  }

  /// The table of shared variables the cell's devices use: a split cell's controllers share the cell's.
  ipc::CellVariables& variables() { return part_ ? part_->shared->layout().variables : segment_->layout().variables; }
  /// The net that declares the shared variables: a part's come from the whole net.
  const net::CompiledNet& variables_net() const { return part_ ? *part_->whole : *net_; }

  /// Defines the net's shared variables in the segment and gives each fixed-writer variable to its device;
  /// a new mutex-guarded one starts with no holder (paper Fig. 18). One already there (a resumed segment, or
  /// the old net's on a reload) keeps its value and its holder: a resumed segment's holders were cleared and
  /// are set again from the marking, and on a reload the mutex token's state carries over.
  bool define_variables() {
    std::string error;
    variable_cells_ = detail::define_net_variables(variables(), variables_net(),
                                                   [this](const std::string& d) { return holder_id(d); }, error);
    if (!error.empty()) {
      err_ << error << "\n";
      return false;
    }
    // Per transition of the running net, whom its firing hands which variable to (a part fires the whole net's
    // transitions under their own ids: local ones, and the commit of a shared one).
    const net::CompiledNet& declared = variables_net();
    handovers_.assign(net_->transition_count(), {});
    for (net::TransitionId t = 0; t < net_->transition_count(); ++t) {
      const std::int64_t source = part_ ? declared.find_transition(net_->transition_ids[t]) : t;
      if (source < 0) continue;
      for (const auto& h : declared.handovers[static_cast<std::size_t>(source)]) {
        const ipc::EndpointId to =
            h.action < 0 ? ipc::no_endpoint : holder_id(declared.actions[static_cast<std::size_t>(h.action)].device);
        handovers_[t].emplace_back(variable_cells_[h.variable], to);
      }
    }
    return true;
  }

  /// The id the shared variables know the device named `name` by (one of the cell's; checked before): its
  /// endpoint, and in a split cell its index in the whole cell, which no two controllers' devices share.
  ipc::EndpointId holder_id(const std::string& name) const {
    const auto index = find_device(cell_devices(), name);
    assert(index && "variable writer checked against the cell's devices");
    return index ? static_cast<ipc::EndpointId>(*index) : ipc::no_endpoint;
  }

  /// The devices of the whole cell: this supervisor's, or for a part of a split cell every part's.
  const std::vector<DeviceConfig>& cell_devices() const { return part_ ? part_->cell_devices : config_.devices; }

  /// Why a reloaded net's shared variables cannot be served by the running cell (none: they can).
  std::vector<std::string> variable_refusals(const net::CompiledNet& next) const {
    std::vector<std::string> out;
    const auto& table = segment_->layout().variables;
    std::size_t fresh = 0;
    for (const auto& d : detail::unknown_writers(next, config_.devices, config_.cell)) out.push_back(d.message);
    for (const auto& v : next.variables) {
      const int cell = table.find(v.name);
      if (cell < 0) {
        ++fresh;
      } else if (table.size(cell) != v.doubles * sizeof(double)) {
        out.push_back("shared variable '" + v.name + "' holds " + std::to_string(table.size(cell) / sizeof(double)) +
                      " numbers in the running cell and " + std::to_string(v.doubles) + " in the new net");
      }
    }
    if (table.defined_count() + fresh > ipc::CellVariables::capacity) {
      out.push_back("the new net's " + std::to_string(fresh) + " new shared variables do not fit the cell's table (" +
                    std::to_string(ipc::CellVariables::capacity - table.defined_count()) + " free)");
    }
    return out;
  }

  /// P and V of paper Fig. 18: a firing that takes a mutex place's token hands its variables to the device
  /// of the action place it marks; one that puts the token back clears the holder.
  void hand_over_variables(net::TransitionId t) {
    auto& table = variables();
    for (const auto& [cell, to] : handovers_[t]) table.set_holder(cell, to);
  }

  // --- journal and resume ---------------------------------------------------------------------------------

  /// Tells the devices the supervisor is alive (they stop their motion when it falls silent).
  void beat() { segment_->layout().header.supervisor_beat_ns.store(ipc::monotonic_ns(), std::memory_order_relaxed); }

  bool read_journal_for_resume() {
    if (config_.journal.empty()) {
      err_ << config_.file << ": --resume needs a journal: the cell configuration has no `journal:`\n";
      return false;
    }
    auto read = read_journal(config_.journal, *net_, options_.resume_intact);
    if (!read.image) {
      err_ << read.error << "\n";
      return false;
    }
    resumed_ = std::move(read.image);
    if (!resumed_->damage.empty()) {
      log_ << stamp() << "journal damaged: " << resumed_->damage << "; resuming from record "
           << resumed_->records - 1 << ", the last intact one (--resume-intact)\n";
    }
    // The cell clock goes on from where it was, so that restored timeouts keep their meaning.
    const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::steady_clock::now().time_since_epoch()).count();
    clock_ = detail::CellClock(std::min<std::int64_t>(resumed_->clock_origin_ns, now), resumed_->time_scale);
    return true;
  }

  void restore_from_journal() {
    const JournalImage& image = *resumed_;
    // A device stops its motion once the supervisor falls silent, so the time without a supervisor is not
    // the device's: a restored command's timeout moves on by it (from the last record, so a little more).
    engine::EngineState state = image.engine;
    const double downtime = std::max(0.0, clock_.now() - state.now);
    for (auto& timeout : state.timeouts) timeout.at += downtime;
    engine_->restore(state);
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) {
      const std::uint64_t seq = image.engine.running_command[p];
      if (seq == 0) continue;
      const auto device = device_of_action_[static_cast<std::size_t>(net_->place_action[p])];
      commands_[seq] = Running{p, device, seq, true};
    }
    commands_per_device_ = image.commands_per_device;
    alarms_ = image.alarms;
    std::string marked;
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) {
      if (image.engine.tokens[p] > 0) marked += (marked.empty() ? "" : " ") + net_->place_ids[p];
    }
    for (net::SignalId s = 0; s < net_->signals.size(); ++s) {
      const net::GateKind kind = net_->signals[s].kind;
      if (engine_->signal(s) && (kind == net::GateKind::FAILED || kind == net::GateKind::TIMEOUT) &&
          net_->signal_touches[s].empty()) {
        unhandled_alarms_.push_back(net_->signals[s].name);
      }
    }
    log_ << stamp() << "resumed from journal " << config_.journal << " (" << image.records << " records"
         << (image.clean_stop ? ", ended by an orderly stop" : "") << "): " << image.engine.firing_seq
         << " firings, marking: " << (marked.empty() ? "(empty)" : marked) << ", running commands: "
         << commands_.size() << "\n";
  }

  bool open_journal() {
    std::string error;
    journal_ = resumed_ ? JournalWriter::resume(config_.journal, config_.journal_sync, net_, *resumed_, error)
                        : JournalWriter::start(config_.journal, config_.journal_sync, net_, config_.cell,
                                               clock_.origin_ns(), clock_.scale(), engine_->state(), error);
    if (!journal_) err_ << error << "\n";
    return journal_ != nullptr;
  }

  /// The journal's records name places of one net: after a reload it starts anew (the old one is kept as
  /// JOURNAL.old) with the new net's file and the marking carried over, so a resume runs the new net.
  void restart_journal_for_reload() {
    if (!journal_) return;
    std::string error;
    journal_ = JournalWriter::start(config_.journal, config_.journal_sync, net_, config_.cell, clock_.origin_ns(),
                                    clock_.scale(), engine_->state(), error);
    journal_dirty_ = false;  // the start record holds the state as it is now
    if (!journal_) {
      // The new net runs; only a crash from now on could not be resumed. Said loudly, not fatal.
      log_ << stamp() << "journal: cannot start it anew for the reloaded net: " << error << "; the cell runs unjournaled\n";
    }
  }

  void journal_fired(net::TransitionId t) {
    // The action places this firing marked: their commands follow at once (Engine::fire), journaled each.
    std::vector<net::PlaceId> marked;
    const auto tokens = engine_->marking();
    for (const auto& out : net_->outputs[t]) {
      if (net_->place_action[out.place] >= 0 && tokens[out.place] == out.weight) marked.push_back(out.place);
    }
    journal_->fired(t, engine_->state(), marked);
  }

  /// Puts a command on its device's ring; waits out back-pressure rather than lose it.
  void send_command(std::size_t device, std::uint64_t id, net::PlaceId place) {
    const auto action_index = static_cast<std::size_t>(net_->place_action[place]);
    const net::ActionBinding& action = net_->actions[action_index];
    auto& ring = segment_->layout().endpoints[devices_[device].endpoint].to_device;
    // By name: a device never looks into the net, so a hot reload needs nothing from it.
    const ipc::Command command{id, net_->place_ids[place], action.command, action.program, action.positions,
                               action_params_[action_index]};
    // Back-pressure from a device that does not drain its ring: wait rather than lose the command.
    while (ipc::send(ring, command) == ipc::PushStatus::FULL) {
      beat();
      std::this_thread::sleep_for(BACK_PRESSURE_PAUSE);
    }
  }

  /// Sends a device a message of the protocol (stop, a question), waiting out back-pressure for a while.
  void send_control(ipc::EndpointId endpoint, const ipc::Message& message) {
    auto& ring = segment_->layout().endpoints[endpoint].to_device;
    for (int tries = 0; ipc::send(ring, message) == ipc::PushStatus::FULL && tries < 1000; ++tries) {
      std::this_thread::sleep_for(BACK_PRESSURE_PAUSE);
    }
  }

  /// After a device attached: ask it what became of its last command.
  void ask_last_command(ipc::EndpointId endpoint) {
    if (endpoint >= devices_.size()) return;
    devices_[endpoint].answered = false;
    send_control(endpoint, ipc::AskLastCommand{});
  }

  /// The device's answer settles each command restored from the journal for it: never sent twice.
  void settle_restored_commands(std::size_t device, const ipc::LastCommand& last) {
    devices_[device].answered = true;
    for (auto it = commands_.begin(); it != commands_.end();) {
      Running& running = it->second;
      if (running.device != device || !running.unconfirmed) {
        ++it;
        continue;
      }
      running.unconfirmed = false;
      const auto verdict = detail::judge_restored_command(running.seq, last);
      log_ << stamp() << "device " << devices_[device].name << " " << verdict.why << " (place "
           << net_->place_ids[running.place] << ")\n";
      using Kind = detail::CommandVerdict::Kind;
      if (verdict.kind == Kind::SEND_AGAIN) send_command(device, it->first, running.place);
      if (verdict.kind == Kind::DONE || verdict.kind == Kind::FAILED) {
        report_end(running, verdict.kind == Kind::DONE, "device " + devices_[device].name + " " + verdict.why);
        it = commands_.erase(it);
      } else {
        ++it;
      }
    }
  }

  void print_variable_summary() {
    auto& table = variables();
    for (std::size_t i = 0; i < variable_cells_.size(); ++i) {
      const auto refused = table.refused_writes(variable_cells_[i]);
      if (refused > 0) {
        log_ << "summary: shared variable " << variables_net().variables[i].name << ": " << refused << " writes refused\n";
      }
    }
  }

  /// Resume: the device processes that outlived the crashed supervisor keep their endpoints; they re-attach.
  void adopt_surviving_processes() {
    if (!resumed_ || segment_->origin() != ipc::SegmentOrigin::RESUMED) return;
    for (auto& d : devices_) {
      if (d.mode != DeviceMode::PROCESS) continue;
      const auto& record = segment_->layout().endpoints[d.endpoint].record;
      const auto state = static_cast<ipc::EndpointState>(record.state.load());
      if (state == ipc::EndpointState::LOST || state == ipc::EndpointState::ATTACH_REQUESTED) {
        d.pid = record.pid.load();
        d.adopted = true;
        log_ << stamp() << "device " << d.name << " (process " << d.pid << ") outlived the supervisor; waiting for it to re-attach\n";
      }
    }
  }

  /// True when an adopted process's liveness lock is gone (it is not our child: waitpid cannot tell).
  bool adopted_gone(const DeviceSlot& d) const { return ipc::lock_holder(segment_->fd(), 1 + d.endpoint) == 0; }

  /// Resume: waits (bounded) for every device's answer, then sends the commands no device was ever sent.
  void finish_resume() {
    if (!resumed_) return;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    auto all_answered = [&] {
      return std::all_of(devices_.begin(), devices_.end(), [](const DeviceSlot& d) { return d.answered; });
    };
    while (!all_answered() && std::chrono::steady_clock::now() < deadline) {
      beat();
      handle_peer_events();
      drain_devices();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (auto& [id, running] : commands_) {
      if (!running.unconfirmed) continue;
      // A device that does not answer cannot say what became of its command: the net's failed:PLACE decides.
      log_ << stamp() << "device " << devices_[running.device].name << " did not say what became of command "
           << running.seq << ": it fails\n";
      running.unconfirmed = false;
      engine_->report_status(running.place, engine::CommandStatus::FAILED, running.seq);
    }
    forget_abandoned_commands();
    for (net::PlaceId p : resumed_->unsent) {
      log_ << stamp() << "place " << net_->place_ids[p] << " was marked but its command never went out: sending it\n";
      engine_->start_command(p);
    }
    journal_dirty_ = true;
  }

  bool spawn(DeviceSlot& slot) {
    const pid_t pid = fork();
    if (pid < 0) {
      err_ << "device '" << slot.name << "': fork failed: " << std::strerror(errno) << "\n";
      return false;
    }
    if (pid == 0) {
      execl(options_.device_program.c_str(), options_.device_program.c_str(), "device", "--cell", config_.cell.c_str(),
            "--name", slot.name.c_str(), "--plugin", slot.plugin.c_str(), static_cast<char*>(nullptr));
      std::fprintf(stderr, "device %s: cannot start %s: %s\n", slot.name.c_str(), options_.device_program.c_str(),
                   std::strerror(errno));
      _exit(127);
    }
    slot.pid = pid;
    slot.adopted = false;
    log_ << stamp() << "device " << slot.name << " started as process " << pid << "\n";
    return true;
  }

  /// True (with the reason printed) when a device failed before attaching.
  bool device_failed(DeviceSlot& slot) {
    if (slot.host && !slot.host->failure().empty()) {
      err_ << slot.host->failure() << "\n";
      return true;
    }
    if (slot.pid > 0) {
      int status = 0;
      if (waitpid(slot.pid, &status, WNOHANG) == slot.pid) {
        // A process the dead supervisor started may attach after our adoption check: then ours, finding the
        // endpoint taken, exits, and the survivor is the device.
        // (OFD locks name no owner: the holder's pid is the one it wrote into the endpoint's record.)
        const bool held = ipc::lock_holder(segment_->fd(), 1 + slot.endpoint) != 0;
        const pid_t holder = segment_->layout().endpoints[slot.endpoint].record.pid.load();
        if (resumed_ && held && holder > 0 && holder != slot.pid) {
          log_ << stamp() << "device " << slot.name << " (process " << holder
               << ") of the dead supervisor took the endpoint first; it serves the cell\n";
          slot.pid = holder;
          slot.adopted = true;
          return false;
        }
        err_ << "device '" << slot.name << "': its process exited before attaching (status "
             << (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)) << ")\n";
        slot.pid = -1;
        return true;
      }
    }
    return false;
  }

  bool start_devices() {
    adopt_surviving_processes();
    for (auto& d : devices_) {
      if (d.host) d.host->start();
      if (d.mode == DeviceMode::PROCESS && !d.adopted && !spawn(d)) return false;
    }
    std::vector<bool> attached(devices_.size(), false);
    const auto started = std::chrono::steady_clock::now();
    const auto deadline = started + std::chrono::seconds(10);
    std::size_t count = 0;
    while (count < devices_.size() && std::chrono::steady_clock::now() < deadline) {
      beat();
      for (const auto& event : monitor_->poll()) {
        if (event.kind == ipc::PeerEventKind::ATTACHED && event.endpoint < attached.size() && !attached[event.endpoint]) {
          attached[event.endpoint] = true;
          ++count;
          trace(TraceKind::DEVICE, event.endpoint, {1});
          ask_last_command(event.endpoint);
        }
      }
      for (auto& d : devices_) {
        if (device_failed(d)) return false;
        if (d.adopted && !attached[d.endpoint] && std::chrono::steady_clock::now() > started + std::chrono::seconds(1) &&
            adopted_gone(d)) {
          log_ << stamp() << "device " << d.name << " (process " << d.pid << ") died before re-attaching\n";
          d.adopted = false;
          if (!spawn(d)) return false;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (count < devices_.size()) {
      err_ << config_.file << ": not every device attached within 10 s\n";
      return false;
    }
    // A device raises its first signals (a sensor's present state) in its first step and beats after it:
    // wait for each one's first beat after all attached, so --until-idle never finds the net idle before
    // the devices have said what they see.
    const std::uint64_t all_attached_ns = ipc::monotonic_ns();
    for (const auto& d : devices_) {
      const auto& record = segment_->layout().endpoints[d.endpoint].record;
      while (record.last_heartbeat_ns.load() <= all_attached_ns && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    log_ << stamp() << "cell '" << config_.cell << "' up: net " << net_->name << " (" << net_->place_count()
         << " places, " << net_->transition_count() << " transitions), " << devices_.size() << " devices, control "
         << server_->path() << "\n";
    finish_resume();
    // A resumed cell has its `start` as journaled, unless the crash came before anything fired: then the
    // raise may never have been journaled, and raising it again changes nothing when it was.
    if (config_.autostart && (!resumed_ || resumed_->engine.firing_seq == 0)) {
      const auto start = net_->find_signal("start");
      if (start < 0) {
        // (A split cell's start is one controller's: the others learn of it through gates.)
        if (!part_) log_ << stamp() << "autostart: the net has no `start` signal; nothing raised\n";
      } else {
        engine_->set_signal(static_cast<net::SignalId>(start), true);
        autostart_signal_ = start;
      }
    }
    return true;
  }

  void drain_devices() {
    ipc::Message message;
    for (auto& d : devices_) {
      auto& ring = segment_->layout().endpoints[d.endpoint].to_engine;
      while (ipc::receive(ring, *frame_, decoder_, message) == ipc::ReceiveStatus::OK) {
        if (const auto* status = std::get_if<ipc::Status>(&message)) {
          if (status->kind == ipc::StatusKind::PROGRESS) continue;
          auto it = commands_.find(status->command_id);
          if (it == commands_.end()) continue;  // a status of a command the net no longer waits for
          const bool done = status->kind == ipc::StatusKind::DONE;
          if (it->second.unconfirmed) {
            // A restored command whose end the device kept for us (it came while no supervisor listened).
            log_ << stamp() << "device " << d.name << " " << (done ? "finished" : "failed") << " command "
                 << it->second.seq << " meanwhile (place " << net_->place_ids[it->second.place] << ")\n";
          }
          detail::lttng_status(config_.cell, net_->place_ids[it->second.place], it->second.seq, done);
          report_end(it->second, done, status->message);
          commands_.erase(it);
        } else if (const auto* signal = std::get_if<ipc::Signal>(&message)) {
          // A device names its signals locally; the net that runs now knows them as DEVICE.NAME.
          signal_name_.assign(d.name).append(".").append(signal->name);
          const bool forwarded = gates_ && gates_->forward_device_signal(signal_name_, signal->value != 0.0);
          if (const auto s = net_->find_signal(signal_name_); s >= 0) {
            engine_->set_signal(static_cast<net::SignalId>(s), signal->value != 0.0);
          } else if (!forwarded) {
            ++unknown_signals_;
          }
        } else if (const auto* sample = std::get_if<ipc::Sample>(&message)) {
          record_sample(d, *sample);
        } else if (const auto* last = std::get_if<ipc::LastCommand>(&message)) {
          settle_restored_commands(d.endpoint, *last);
        }
      }
    }
  }

  /// Keeps a device's summary values and writes the sample to the trace (its first three values).
  void record_sample(const DeviceSlot& device, const ipc::Sample& sample) {
    const double time_s =
        (static_cast<double>(sample.time_ns) - static_cast<double>(clock_.origin_ns())) * 1e-9 * clock_.scale();
    const std::uint32_t id = reports_.record(device.name, std::string(sample.name), sample.values, time_s);
    if (!options_.trace_ring) return;
    ipc::TraceEvent event;
    event.time_ns = sample.time_ns;
    event.kind = static_cast<std::uint32_t>(TraceKind::SAMPLE);
    event.subject = id;
    event.values[0] = device.endpoint;
    event.values[1] = sample.values.size();
    for (std::size_t i = 0; i < 3 && i < sample.values.size(); ++i) {
      event.values[2 + i] = std::bit_cast<std::uint64_t>(sample.values[i]);
    }
    segment_->layout().trace.write(event);
  }

  void handle_peer_events() {
    for (const auto& event : monitor_->poll()) {
      if (event.endpoint >= devices_.size()) continue;
      DeviceSlot& slot = devices_[event.endpoint];
      const std::string& name = slot.name;
      if (event.kind == ipc::PeerEventKind::LOST) {
        trace(TraceKind::DEVICE, event.endpoint, {2});
        log_ << stamp() << "device " << name << " lost: " << event.reason << "\n";
        if (slot.pid > 0) {
          // Its process is gone or hung: make sure it is gone, then start a new one, which re-attaches.
          kill(slot.pid, SIGKILL);
          waitpid(slot.pid, nullptr, 0);
          slot.pid = -1;
          slot.respawn_at = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
        }
        ++lost_devices_;
        drain_devices();
        // Its running commands will not end: they fail, so the net's failed:PLACE handling takes over.
        for (auto it = commands_.begin(); it != commands_.end();) {
          if (it->second.device == event.endpoint) {
            report_end(it->second, false, "device " + name + " lost: " + event.reason);  // replay needs every status
            it = commands_.erase(it);
          } else {
            ++it;
          }
        }
        if (auto s = net_->find_signal(name + ".lost"); s >= 0) engine_->set_signal(static_cast<net::SignalId>(s), true);
      } else if (event.kind == ipc::PeerEventKind::ATTACHED) {
        trace(TraceKind::DEVICE, event.endpoint, {1});
        ask_last_command(event.endpoint);
        if (auto s = net_->find_signal(name + ".lost"); s >= 0) engine_->set_signal(static_cast<net::SignalId>(s), false);
      }
    }
  }

  json post(std::function<json()> task, std::chrono::milliseconds limit = CONTROL_ANSWER_LIMIT) {
    auto packaged = std::make_shared<std::packaged_task<json()>>(std::move(task));
    auto answer = packaged->get_future();
    {
      std::lock_guard lock(tasks_mutex_);
      tasks_.push([packaged] { (*packaged)(); });
    }
    tasks_pending_.store(true, std::memory_order_release);
    segment_->layout().engine_doorbell.ring();
    if (answer.wait_for(limit) != std::future_status::ready) {
      throw ipc::ControlError("busy", "the engine did not answer in time");
    }
    return answer.get();
  }

  void run_tasks() {
    std::queue<std::function<void()>> tasks;
    tasks_pending_.store(false, std::memory_order_relaxed);
    {
      std::lock_guard lock(tasks_mutex_);
      std::swap(tasks, tasks_);
    }
    while (!tasks.empty()) {
      tasks.front()();
      tasks.pop();
    }
  }

  net::SignalId signal_named(const json& args, const char* key, bool external_only) {
    if (!args.contains(key) || !args[key].is_string()) {
      throw ipc::ControlError("malformed_request", std::string("expected {\"") + key + "\": NAME}");
    }
    const std::string name = args[key];
    const auto id = net_->find_signal(name);
    if (id < 0 || (external_only && net_->signals[static_cast<std::size_t>(id)].kind != net::GateKind::SIGNAL)) {
      throw ipc::ControlError("no_such_signal", "the net of cell '" + config_.cell + "' has no " +
                                                    (external_only ? "external " : "") + "signal '" + name + "'");
    }
    return static_cast<net::SignalId>(id);
  }

  json status_json() const {
    json marking = json::object();
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) marking[net_->place_ids[p]] = engine_->marking()[p];
    json devices = json::array();
    ipc::EndpointCounters cell_counters;
    for (std::size_t i = 0; i < devices_.size(); ++i) {
      const ipc::EndpointCounters counters = segment_->layout().endpoints[devices_[i].endpoint].counters();
      cell_counters += counters;
      json current = nullptr;
      for (const auto& [id, running] : commands_) {
        if (running.device == i) {
          const auto& action = net_->actions[static_cast<std::size_t>(net_->place_action[running.place])];
          current = {{"place", net_->place_ids[running.place]}, {"command", action.command}, {"seq", running.seq}};
        }
      }
      devices.push_back({{"name", devices_[i].name},
                         {"mode", devices_[i].mode == DeviceMode::PROCESS ? "process" : "in_process"},
                         {"pid", devices_[i].pid > 0 ? devices_[i].pid : getpid()},
                         {"state", monitor_->attached(static_cast<ipc::EndpointId>(i)) ? "attached" : "lost"},
                         {"command", current},
                         {"counters", counters_json(counters)}});
    }
    json alarms = json::array();
    for (net::SignalId s = 0; s < net_->signals.size(); ++s) {
      const auto& info = net_->signals[s];
      const bool alarm_kind = info.kind == net::GateKind::FAILED || info.kind == net::GateKind::TIMEOUT ||
                              std::find_if(net_->actions.begin(), net_->actions.end(),
                                           [&](const net::ActionBinding& a) { return a.alarm == info.name; }) != net_->actions.end();
      if (alarm_kind && engine_->signal(s)) alarms.push_back({{"name", info.name}, {"message", alarm_message(info.name)}});
    }
    return {{"cell", config_.cell},
            {"net",
             {{"name", identity_.name},
              {"file", identity_.file},
              {"hash", base::to_hex(identity_.hash)},
              {"generation", identity_.generation}}},
            {"marking", marking},
            {"devices", devices},
            {"alarms", alarms},
            {"forces", detail::forces_json(*engine_)},
            {"unknown_signals", unknown_signals_},
            {"counters", counters_json(cell_counters)},
            {"firings", engine_->firings()},
            {"reports", reports_.reports_json()},
            {"samples", reports_.samples_json()},
            {"uptime_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count()},
            {"split", split_json()}};
  }

  /// What an endpoint (or the sum of a cell's) counted of what went wrong without stopping anything.
  static json counters_json(const ipc::EndpointCounters& counters) {
    return {{"signals_dropped", counters.signals_dropped},
            {"samples_dropped", counters.samples_dropped},
            {"malformed_frames", counters.malformed_frames},
            {"refused_messages", counters.refused_messages}};
  }

  /// The message of a raised alarm ("" when it has none).
  [[nodiscard]] std::string alarm_message(std::string_view alarm) const {
    const auto it = alarm_messages_.find(alarm);
    return it == alarm_messages_.end() ? std::string() : it->second;
  }

  /// For a part of a split cell: whether it is idle and how many gate messages it exchanged (the launcher sees
  /// the cell idle when every part is and the sums match: nothing in flight); null for a whole cell.
  json split_json() const {
    if (!part_) return nullptr;
    return {{"cell", part_->cell},
            {"controller", part_->plan.parts[part_->me].controller},
            {"idle", quiet() && !gates_->pending() && !gates_->backlogged()},
            {"gates_sent", gates_->sent()},
            {"gates_received", gates_->received()}};
  }

  void register_verbs() {
    server_->register_verb("status", [this](const json&) { return post([this] { return status_json(); }); });
    server_->register_verb("signal", [this](const json& args) {
      return post([this, args] {
        if (args.contains("name") && args["name"] == "estop") {
          const bool on = !args.contains("value") || (args["value"].is_boolean() ? args["value"].get<bool>()
                                                                                  : args["value"].get<double>() != 0);
          if (on) emergency_stop("operator");
          if (auto s = net_->find_signal("estop"); s >= 0) engine_->set_signal(static_cast<net::SignalId>(s), on);
          return json{{"signal", "estop"}, {"value", on}};
        }
        const net::SignalId s = signal_named(args, "name", true);
        bool value = true;
        if (args.contains("value")) {
          const auto& v = args["value"];
          if (v.is_boolean()) {
            value = v.get<bool>();
          } else if (v.is_number()) {
            value = v.get<double>() != 0;
          } else {
            throw ipc::ControlError("malformed_request", "`value` must be true, false or a number");
          }
        }
        engine_->set_signal(s, value);
        // A forced signal keeps its forced value; the write waits for the release.
        return json{{"signal", net_->signals[s].name}, {"value", value}, {"held", engine_->forced(s)}};
      });
    });
    register_live_ops_verbs();
    server_->register_verb("ack", [this](const json& args) {
      return post([this, args] {
        const net::SignalId s = signal_named(args, "alarm", false);
        if (!engine_->acknowledge(s)) {
          throw ipc::ControlError("not_raised", "alarm '" + net_->signals[s].name + "' is not raised");
        }
        unhandled_alarms_.erase(std::remove(unhandled_alarms_.begin(), unhandled_alarms_.end(), net_->signals[s].name),
                                unhandled_alarms_.end());
        return json{{"acknowledged", net_->signals[s].name}};
      });
    });
    // Immutable after start, so answered on the server's thread: what a `cellnet device` process needs.
    server_->register_verb("device_info", [this](const json& args) {
      const std::string name = args.value("name", "");
      for (const auto& d : devices_) {
        if (d.name != name) continue;
        return json{{"endpoint", d.endpoint},           {"plugin", d.plugin},
                    {"params", d.params},
                    {"plugin_dirs", config_.plugin_dirs}, {"clock_origin_ns", clock_.origin_ns()},
                    {"time_scale", clock_.scale()},     {"step_period_s", config_.limits.step_period_s},
                    {"heartbeat_s", config_.limits.heartbeat_s},
                    {"config", config_.file}};
      }
      throw ipc::ControlError("no_such_device", "cell '" + config_.cell + "' has no device '" + name + "'");
    });
    register_trace_verbs();
    server_->register_verb("stop", [this](const json&) {
      g_requests.stop.store(true);
      return json{{"stopping", config_.cell}};
    });
  }

  /// force, release, why and reload (issue 7).
  void register_live_ops_verbs() {
    server_->register_verb("force", [this](const json& args) {
      return post([this, args] {
        const net::SignalId s = signal_named(args, "name", false);
        if (!args.contains("value") || !(args["value"].is_boolean() || args["value"].is_number())) {
          throw ipc::ControlError("malformed_request", "`value` must be true, false or a number");
        }
        const bool value = args["value"].is_boolean() ? args["value"].get<bool>() : args["value"].get<double>() != 0;
        engine_->force(s, value);
        trace(TraceKind::FORCE, s, {1, value ? 1U : 0U});
        log_ << stamp() << "FORCE " << net_->signals[s].name << " = " << (value ? 1 : 0) << "\n";
        return json{{"signal", net_->signals[s].name}, {"value", value}, {"held", engine_->held(s)}};
      });
    });
    server_->register_verb("release", [this](const json& args) {
      return post([this, args] {
        const net::SignalId s = signal_named(args, "name", false);
        if (!engine_->release(s)) {
          throw ipc::ControlError("not_forced", "signal '" + net_->signals[s].name + "' is not forced");
        }
        trace(TraceKind::FORCE, s, {0, engine_->signal(s) ? 1U : 0U});
        log_ << stamp() << "RELEASE " << net_->signals[s].name << " (now " << (engine_->signal(s) ? 1 : 0) << ")\n";
        return json{{"signal", net_->signals[s].name}, {"value", engine_->signal(s)}};
      });
    });
    server_->register_verb("why", [this](const json& args) {
      if (!args.contains("transition") || !args["transition"].is_string()) {
        throw ipc::ControlError("malformed_request", R"(expected {"transition": NAME})");
      }
      return post([this, args] { return detail::why_json(*engine_, args["transition"].get<std::string>()); });
    });
    // Loading and analysing happen here, on the server's thread, so the engine keeps firing meanwhile;
    // only the swap itself is posted to the engine thread, where it falls between two firings.
    server_->register_verb("reload", [this](const json& args) {
      if (part_) {
        throw ipc::ControlError("refused", "cell '" + config_.cell + "' is one controller of split cell '" + part_->cell +
                                               "': a split cell is not reloaded on-line yet (run it whole to reload)");
      }
      auto prepared = std::make_shared<detail::PreparedReload>(detail::prepare_reload(args, config_.cell, device_names()));
      auto called_off = std::make_shared<std::atomic<bool>>(false);
      auto started = std::make_shared<std::atomic<bool>>(false);
      try {
        return post(
            [this, prepared, called_off, started] {
              started->store(true);
              if (called_off->load()) throw ipc::ControlError("busy", "called off");
              return swap_net(*prepared);
            },
            RELOAD_SWAP_LIMIT);
      } catch (const ipc::ControlError& e) {
        called_off->store(true);
        if (e.code() == "busy" && started->load()) {
          throw ipc::ControlError("busy", "the engine was slow to swap; check `cellnet status` for the net it runs");
        }
        throw;
      }
    });
  }

  std::vector<std::string> device_names() const {
    std::vector<std::string> out;
    for (const auto& d : cell_devices()) out.push_back(d.name);
    return out;
  }

  /// Per action of net_: its device's index and its parameters in wire form.
  void bind_actions() {
    device_of_action_.clear();
    action_params_.clear();
    for (const auto& action : net_->actions) {
      // (Checked against the devices before anything runs; a part's mirror places name other parts' devices,
      // and never send.)
      device_of_action_.push_back(find_device(config_.devices, action.device).value_or(0));
      action_params_.push_back(ipc::encode_params(action.params));
    }
  }

  /// The engine thread's half of a reload: refuses what would drop state, else swaps between two firings.
  json swap_net(const detail::PreparedReload& prepared) {
    auto refusals = reload_refusals(*engine_, *prepared.net);
    for (auto& r : variable_refusals(*prepared.net)) refusals.push_back(std::move(r));
    if (!refusals.empty()) {
      std::string text;
      for (const auto& r : refusals) text += (text.empty() ? "" : "\n") + prepared.identity.file + ": " + r;
      throw ipc::ControlError("refused", text + "\n(the old net keeps running)");
    }
    auto next = std::make_unique<engine::Engine>(prepared.net, *engine_);
    // Commands in flight keep their ids; they now belong to the new net's place of the same name.
    for (auto it = commands_.begin(); it != commands_.end();) {
      const auto place = prepared.net->find_place(net_->place_ids[it->second.place]);
      if (place < 0 || next->running_command(static_cast<net::PlaceId>(place)) != it->second.seq) {
        it = commands_.erase(it);  // abandoned before the reload: the old net no longer waited for it
      } else {
        it->second.place = static_cast<net::PlaceId>(place);
        ++it;
      }
    }
    const NetIdentity old = identity_;
    // The old net's last changes go to its journal, in its own terms, before the new net's journal begins.
    if (journal_) journal_written();
    engine_->remove_observer(this);
    engine_ = std::move(next);
    net_ = prepared.net;
    identity_ = prepared.identity;
    identity_.generation = old.generation + 1;
    bind_actions();
    const bool defined = define_variables();  // refused above when they could not be
    assert(defined);
    (void)defined;
    restart_journal_for_reload();
    engine_->add_observer(this);
    trace(TraceKind::RELOAD, static_cast<std::uint32_t>(identity_.generation),
          {old.hash, identity_.hash, net_->place_count(), net_->transition_count()});
    log_ << stamp() << "RELOAD generation " << identity_.generation << ": net " << old.name << " ("
         << base::to_hex(old.hash) << ") -> " << identity_.name << " (" << base::to_hex(identity_.hash) << ") from "
         << identity_.file << "\n";
    return json{{"generation", identity_.generation},
                {"old", {{"name", old.name}, {"hash", base::to_hex(old.hash)}}},
                {"new", {{"name", identity_.name}, {"hash", base::to_hex(identity_.hash)}, {"file", identity_.file}}},
                {"states", prepared.analysis.states},
                {"partial", prepared.analysis.partial},
                {"warnings", prepared.warnings}};
  }

  /// What `cellnet trace` needs to name the events of the trace ring: the net's tables, and (taken on the
  /// engine thread, the ring's one writer) the marking together with the ring position it belongs to.
  json net_json() const {
    json places = json::array();
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) {
      const auto action = net_->place_action[p];
      places.push_back({{"id", net_->place_ids[p]},
                        {"initial", net_->initial[p]},
                        {"device", action < 0 ? -1 : static_cast<std::int64_t>(device_of_action_[static_cast<std::size_t>(action)])},
                        {"command", action < 0 ? "" : net_->actions[static_cast<std::size_t>(action)].command}});
    }
    auto arcs = [](const std::vector<net::WeightedPlace>& list) {
      json out = json::array();
      for (const auto& a : list) out.push_back({a.place, a.weight});
      return out;
    };
    json transitions = json::array();
    for (net::TransitionId t = 0; t < net_->transition_count(); ++t) {
      transitions.push_back({{"id", net_->transition_ids[t]}, {"in", arcs(net_->inputs[t])}, {"out", arcs(net_->outputs[t])}});
    }
    json signals = json::array();
    static constexpr const char* kinds[] = {"signal", "place", "done", "failed", "timeout"};
    for (const auto& info : net_->signals) {
      const bool action_alarm = std::find_if(net_->actions.begin(), net_->actions.end(), [&](const net::ActionBinding& a) {
                                  return a.alarm == info.name;
                                }) != net_->actions.end();
      signals.push_back({{"name", info.name}, {"kind", kinds[static_cast<int>(info.kind)]}, {"alarm", action_alarm}});
    }
    json devices = json::array();
    for (const auto& d : devices_) devices.push_back(d.name);
    json marking = json::array();
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) marking.push_back(engine_->marking()[p]);
    return {{"cell", config_.cell},
            {"net",
             {{"name", net_->name},
              {"file", std::filesystem::absolute(net_->file).string()},
              {"hash", base::to_hex(identity_.hash)},
              {"generation", identity_.generation}}},
            {"config", std::filesystem::absolute(config_.file).string()},
            {"samples", reports_.samples_json()},
            {"places", places},
            {"transitions", transitions},
            {"signals", signals},
            {"devices", devices},
            {"clock_origin_ns", clock_.origin_ns()},
            {"time_scale", clock_.scale()},
            {"allow_breakpoints", config_.allow_breakpoints},
            {"held", engine_->held() < 0 ? json(nullptr) : json(net_->transition_ids[static_cast<std::size_t>(engine_->held())])},
            {"marking", marking},
            {"firings", engine_->firings()},
            {"trace", {{"written", segment_->layout().trace.written()}, {"capacity", ipc::trace_ring_capacity}}}};
  }

  void require_breakpoints() const {
    if (!config_.allow_breakpoints) {
      throw ipc::ControlError("breakpoints_not_allowed", "cell '" + config_.cell + "' does not allow breakpoints (" +
                                                             config_.file + " needs `allow_breakpoints: true`)");
    }
  }

  /// `net`, `break` and `continue`: the tracer's verbs. They run on the engine thread, between two firings.
  void register_trace_verbs() {
    server_->register_verb("net", [this](const json&) { return post([this] { return net_json(); }); });
    server_->register_verb("break", [this](const json& args) {
      return post([this, args] {
        require_breakpoints();
        const std::string name = args.value("transition", "");
        const auto t = net_->find_transition(name);
        if (t < 0) {
          throw ipc::ControlError("no_such_transition", "the net of cell '" + config_.cell + "' has no transition '" + name + "'");
        }
        const bool on = args.value("on", true);
        engine_->set_breakpoint(static_cast<net::TransitionId>(t), on);
        // Removing the breakpoint the engine holds at must not leave it held with nobody to continue it.
        if (!on && engine_->held() == t) engine_->resume();
        return json{{"transition", name}, {"on", on}};
      });
    });
    server_->register_verb("continue", [this](const json&) {
      return post([this] {
        require_breakpoints();
        const auto held = engine_->held();
        if (held < 0 || !engine_->resume()) throw ipc::ControlError("not_held", "the engine of cell '" + config_.cell + "' is not held at a breakpoint");
        return json{{"continued", net_->transition_ids[static_cast<std::size_t>(held)]}};
      });
    });
  }

  void emergency_stop(const std::string& by) {
    log_ << stamp() << "EMERGENCY STOP (" << by << "): every device told to stop\n";
    stop_all_motion();
  }

  /// Tells every attached device to stop its motion now, through its ring like any command.
  void stop_all_motion() {
    for (auto& d : devices_) {
      if (!monitor_->attached(d.endpoint)) continue;
      send_control(d.endpoint, ipc::Stop{});
    }
  }

  /// What went wrong without stopping anything (status --json's counters) is logged as a warning when it grows.
  void warn_of_new_counts() {
    for (auto& d : devices_) {
      const ipc::EndpointCounters now = segment_->layout().endpoints[d.endpoint].counters();
      if (now == d.counted) continue;
      d.counted = now;
      log_ << stamp() << "warning: device " << d.name << ": " << now.signals_dropped << " signals and "
           << now.samples_dropped << " samples dropped (too large for the wire), " << now.malformed_frames
           << " malformed frames and " << now.refused_messages << " refused messages on its rings so far\n";
    }
  }

  void respawn_lost_processes() {
    const auto now = std::chrono::steady_clock::now();
    for (auto& d : devices_) {
      if (d.mode == DeviceMode::PROCESS && d.pid < 0 && d.respawn_at != std::chrono::steady_clock::time_point{} &&
          now >= d.respawn_at) {
        d.respawn_at = {};
        spawn(d);
      }
    }
  }

  void stop_devices() {
    for (auto& d : devices_) {
      if (d.host) d.host->request_stop();
      if (d.pid > 0) kill(d.pid, SIGTERM);
    }
    for (auto& d : devices_) {
      if (d.host) d.host->join();
      if (d.pid > 0 && d.adopted) {
        for (int i = 0; i < 200 && !adopted_gone(d); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (!adopted_gone(d)) kill(d.pid, SIGKILL);
        d.pid = -1;
      } else if (d.pid > 0) {
        // A device process gets a moment to stop in order, then is killed.
        for (int i = 0; i < 200 && waitpid(d.pid, nullptr, WNOHANG) == 0; ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        if (waitpid(d.pid, nullptr, WNOHANG) == 0) {
          kill(d.pid, SIGKILL);
          waitpid(d.pid, nullptr, 0);
        }
        d.pid = -1;
      }
    }
  }

  /// Forgets commands the net no longer waits for (their place was emptied by an alarm transition), so a
  /// device that never reports a stopped command cannot keep the cell busy.
  void forget_abandoned_commands() {
    for (auto it = commands_.begin(); it != commands_.end();) {
      if (engine_->running_command(it->second.place) != it->second.seq) {
        it = commands_.erase(it);
      } else {
        ++it;
      }
    }
  }

  bool idle() {
    forget_abandoned_commands();
    return quiet();
  }

  /// True when the net is quiescent and no device runs a command the net still waits for.
  bool quiet() const {
    return engine_->quiescent() && std::none_of(commands_.begin(), commands_.end(), [this](const auto& c) {
             return engine_->running_command(c.second.place) == c.second.seq;
           });
  }

  /// True when the engine has something to do now: a message from a device, a control task, a stop request.
  /// @note The engine thread (the consumer of every to_engine ring).
  bool work_waiting() {
    if (tasks_pending_.load(std::memory_order_acquire) || g_requests.stop.load() || g_requests.estop.load()) return true;
    if (gates_ && gates_->pending()) return true;
    for (const auto& d : devices_) {
      const auto& channel = segment_->layout().endpoints[d.endpoint];
      if (channel.to_engine.has_message()) return true;
      if (channel.record.state.load(std::memory_order_acquire) ==
          static_cast<std::uint32_t>(ipc::EndpointState::ATTACH_REQUESTED)) {
        peer_check_due_ = true;
        return true;
      }
    }
    return false;
  }

  /// Sleeps on the engine's doorbell until work arrives, the next timeout is due, or peers need a check.
  void wait_for_work() {
    const auto now = std::chrono::steady_clock::now();
    auto deadline = next_peer_check_;
    if (const double due = engine_->next_deadline(); due >= 0) {
      // A command timeout is counted on the cell clock; the doorbell waits on the wall clock.
      const auto wall = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(due / clock_.scale()));
      deadline = std::min(deadline, now + wall);
    }
    if (gates_ && gates_->backlogged()) deadline = std::min(deadline, now + GATE_RETRY_PERIOD);
    segment_->layout().engine_doorbell.wait(ipc::cell_wait_policy, deadline, [this] { return work_waiting(); });
  }

  int loop() {
    started_ = std::chrono::steady_clock::now();
    int exit_code = 0;
    for (;;) {
      if (g_requests.stop.load()) {
        log_ << stamp() << "stopping on request\n";
        break;
      }
      if (g_requests.estop.exchange(false)) emergency_stop("SIGUSR1");
      beat();
      if (const auto now = std::chrono::steady_clock::now(); peer_check_due_ || now >= next_peer_check_) {
        peer_check_due_ = false;
        next_peer_check_ = now + PEER_CHECK_PERIOD;
        handle_peer_events();
        respawn_lost_processes();
        warn_of_new_counts();
        if (part_ && ::getppid() != part_->launcher) {
          // Nobody would stop this controller, nor see the cell idle: it leaves in order.
          log_ << stamp() << "the split cell's launcher (process " << part_->launcher << ") is gone: stopping\n";
          break;
        }
      }
      drain_devices();
      run_tasks();
      engine_->advance_time(clock_.now());
      if (gates_) gates_->apply(*engine_);
      engine_->run();
      if (gates_) gates_->publish(*engine_);
      if (lower_autostart_) {
        engine_->set_signal(static_cast<net::SignalId>(std::exchange(autostart_signal_, -1)), false);
        lower_autostart_ = false;
      }
      if (journal_ && !journal_written()) {
        exit_code = 3;
        break;
      }
      // A part stops its split cell on an unhandled alarm, as a whole cell run until idle does.
      if ((options_.until_idle || part_) && !unhandled_alarms_.empty()) {
        exit_code = 3;
        break;
      }
      if (options_.until_idle && idle()) break;
      log_.flush();  // a log read while the cell runs (or after a SIGKILL) shows every line written so far
      wait_for_work();
    }
    stop_devices();
    if (journal_) {
      journal_written();
      journal_->stopped(engine_->state());
    }
    print_summary(exit_code);
    print_variable_summary();
    return exit_code;
  }

  /// Journals what changed since the last record; false (with the reason logged) when the journal failed.
  bool journal_written() {
    if (journal_dirty_) {
      journal_dirty_ = false;
      journal_->changed(engine_->state(), alarms_);
    }
    journal_->tick();
    if (journal_->failure().empty()) return true;
    log_ << stamp() << "journal failed: " << journal_->failure() << "; stopping the cell (it could not be resumed)\n";
    return false;
  }

  void print_summary(int exit_code) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    std::string per_device;
    for (const auto& [d, n] : commands_per_device_) per_device += (per_device.empty() ? "" : ", ") + d + " " + std::to_string(n);
    std::string marked;
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) {
      if (engine_->marking()[p] > 0) marked += (marked.empty() ? "" : " ") + net_->place_ids[p];
    }
    log_ << "summary: cell " << config_.cell << ", " << engine_->firings() << " firings, commands: "
         << (per_device.empty() ? "none" : per_device) << ", alarms: " << alarms_ << ", lost devices: " << lost_devices_
         << ", wall time " << std::fixed << std::setprecision(2) << wall << " s (cell clock " << clock_.now() << " s)\n";
    log_ << "summary: final marking: " << (marked.empty() ? "(empty)" : marked) << "\n";
    reports_.print_summary(log_);
    if (exit_code == 3) {
      std::string names;
      for (const auto& n : unhandled_alarms_) {
        const std::string message = alarm_message(n);
        names += (names.empty() ? "" : ", ") + n + (message.empty() ? "" : " (reason: " + message + ")");
      }
      log_ << "summary: unhandled alarm: " << names << "\n";
    }
  }

  const CellConfig& config_;
  RunOptions options_;
  std::ostream& log_;
  std::ostream& err_;
  detail::CellClock clock_;
  std::shared_ptr<const net::CompiledNet> net_;
  NetIdentity identity_;
  std::vector<std::size_t> device_of_action_;
  PartContext* part_ = nullptr;
  std::unique_ptr<detail::GateExchange> gates_;  ///< a part's gate messages to and from the other controllers
  std::vector<int> variable_cells_;  ///< per variable of variables_net(): its cell in variables()
  /// Per transition of net_: (variable cell, endpoint it goes to; no_endpoint: released) for each handover.
  std::vector<std::vector<std::pair<int, ipc::EndpointId>>> handovers_;
  std::int64_t autostart_signal_ = -1;  ///< `start` while the autostart's pulse is up
  bool lower_autostart_ = false;
  std::vector<std::string> action_params_;  ///< per action: its parameters in wire form (ipc::encode_params)
  std::string signal_name_;                 ///< scratch for DEVICE.NAME lookups
  std::uint64_t unknown_signals_ = 0;       ///< device signals the running net has no gate for
  std::unique_ptr<ipc::CellSegment> segment_;
  std::vector<DeviceSlot> devices_;
  std::unique_ptr<engine::Engine> engine_;
  std::unique_ptr<ipc::PeerMonitor> monitor_;
  std::unique_ptr<ipc::ControlServer> server_;
  std::optional<JournalImage> resumed_;
  std::unique_ptr<JournalWriter> journal_;
  bool journal_dirty_ = false;
  std::unordered_map<std::uint64_t, Running> commands_;  ///< by command id (the engine's command seq)
  std::map<std::string, std::uint64_t> commands_per_device_;
  std::vector<std::string> unhandled_alarms_;
  std::uint64_t alarms_ = 0;
  /// The message of each alarm at its last raise, by name: what a device said with a failed:PLACE, "" for the
  /// others. Shown while the alarm is raised.
  std::map<std::string, std::string, std::less<>> alarm_messages_;
  std::string ending_message_;  ///< while report_end() reports a failure: its message, for on_alarm()
  detail::DeviceReports reports_;
  std::uint64_t lost_devices_ = 0;
  ipc::MessageDecoder decoder_;
  std::unique_ptr<ipc::ReceivedFrame> frame_ = std::make_unique<ipc::ReceivedFrame>();
  std::mutex tasks_mutex_;
  std::queue<std::function<void()>> tasks_;
  std::atomic<bool> tasks_pending_{false};  ///< set by the control thread with the doorbell, cleared by run_tasks
  std::chrono::steady_clock::time_point next_peer_check_{};
  bool peer_check_due_ = false;  ///< an attach request is waiting: check peers without waiting for the period
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

/// One controller's part of a split cell: its devices, its part of the net, the gates to the others.
int run_part(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err) {
  auto split = load_split(config, err);
  if (!split) return 1;
  PartContext part;
  part.plan = std::move(split->plan);
  const int me = part.plan.find(options.part);
  if (me < 0) {
    err << config.file << ": the net has no controller '" << options.part << "'\n";
    return 2;
  }
  part.me = static_cast<std::size_t>(me);
  part.launcher = ::getppid();
  part.cell = config.cell;
  part.whole = compile(split->net);
  CellConfig mine = config;
  mine.cell = part_cell_name(config.cell, options.part);
  mine.journal.clear();
  mine.devices.clear();
  const auto& hosted = part.plan.parts[part.me].devices;
  part.cell_devices = config.devices;
  for (const DeviceConfig& d : config.devices) {
    if (std::find(hosted.begin(), hosted.end(), d.name) != hosted.end()) mine.devices.push_back(d);
  }
  auto shared = ipc::CellSegment::attach(ipc::segment_name(config.cell));
  if (!shared) {
    err << config.file << ": cell '" << config.cell << "' (split, made by `cellnet run --split-by controller`): "
        << shared.error().message << "\n";
    return 3;
  }
  part.shared.emplace(std::move(shared.value()));
  Supervisor supervisor(mine, options, log, err, &part);
  return supervisor.run();
}

}  // namespace

StopRequests& stop_requests() { return g_requests; }

int run_cell(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err) {
  if (!options.part.empty()) return run_part(config, options, log, err);
  Supervisor supervisor(config, options, log, err);
  return supervisor.run();
}

}  // namespace cellnet::runtime
