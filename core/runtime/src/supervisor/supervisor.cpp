// SPDX-License-Identifier: Apache-2.0
// The supervisor's loop: read the devices, the verbs and the clock into the engine, let it fire, write out
// what it did (journal, trace, commands), and sleep until there is work.
#include "supervisor/supervisor.hpp"

#include <unistd.h>

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <thread>
#include <utility>

#include "cellnet/base/overloaded.hpp"
#include "supervisor/alarm_handling.hpp"

namespace cellnet::runtime::detail {
namespace {

// Peers are checked (attach requests, lost processes, heartbeats) at least this often; the doorbell wait
// never sleeps past it, which also bounds how late the engine sees a stop request from a signal handler.
constexpr auto PEER_CHECK_PERIOD = std::chrono::milliseconds(10);
// A full gate ring is retried this often.
constexpr auto GATE_RETRY_PERIOD = std::chrono::milliseconds(1);
// Firings per pass of the loop: a net that never comes to rest (a token going round with no device to wait
// for) still lets stop requests, control verbs and peers in between passes.
constexpr std::uint64_t FIRINGS_PER_PASS = 4096;
// A resumed cell waits this long for every device to say what became of its last command.
constexpr auto RESUME_ANSWER_LIMIT = std::chrono::seconds(10);

}  // namespace

Supervisor::Supervisor(const CellConfig& config, const RunOptions& options, std::ostream& log,
                       std::ostream& err, const PartRole* part)
    : cell_(config, options, log, err, part),
      verbs_(cell_, {[this](const std::string& by) { emergency_stop(by); }, [this] { return quiet(); },
                     [this] { write_outbox(); },
                     [this](const std::string& alarm, const std::string& controller) {
                       hold_for_remote_alarm(alarm, controller);
                     }}) {}

Supervisor::~Supervisor() {
  if (cell_.server) cell_.server->stop();  // no verb may reach what goes below (the fleet stops itself)
}

Outcome Supervisor::run() {
  if (!assemble_cell(cell_)) return Outcome::REFUSED;
  verbs_.register_verbs();
  if (!start()) return Outcome::FAULT;
  return loop();
}

bool Supervisor::start() {
  auto attached = [this](ipc::EndpointId e) {
    if (engine_time_.held()) cell_.router->hold_motion(e, true);  // before it hears of its last command
    cell_.router->ask_last_command(e);
  };
  if (!cell_.fleet->start(attached, [this] { cell_.beat(); })) return false;
  const net::CompiledNet& net = *cell_.net;
  cell_.log.line() << "cell '" << cell_.config.cell << "' up: net " << net.name << " (" << net.place_count()
                   << " places, " << net.transition_count() << " transitions), "
                   << cell_.fleet->slots().size() << " devices, control " << cell_.server->path() << "\n";
  finish_resume();
  raise_autostart();
  if (!cell_.part) service_.ready("cell '" + cell_.config.cell + "' up, control " + cell_.server->path());
  return true;
}

void Supervisor::finish_resume() {
  const auto& resumed = cell_.journal.resumed();
  if (!resumed) return;
  // Waits (bounded) for every device's answer, then sends the commands no device was ever sent.
  const auto deadline = std::chrono::steady_clock::now() + RESUME_ANSWER_LIMIT;
  while (!cell_.router->all_answered() && std::chrono::steady_clock::now() < deadline) {
    cell_.beat();
    if (!cell_.part) service_.alive();
    check_peers();
    read();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  cell_.router->fail_unanswered();
  for (net::PlaceId p : resumed->unsent) {
    cell_.log.line() << "place " << cell_.net->place_ids[p]
                     << " was marked but its command never went out: sending it\n";
    cell_.engine->start_command(p);
  }
}

void Supervisor::raise_autostart() {
  // A resumed cell has its `start` as journaled, unless the crash came before anything fired: then the raise
  // may never have been journaled, and raising it again changes nothing when it was.
  const auto& resumed = cell_.journal.resumed();
  if (!cell_.config.autostart || (resumed && resumed->engine.firing_seq != 0)) return;
  const auto start = cell_.net->find_signal("start");
  if (start < 0) {
    // (A split cell's start is one controller's: the others learn of it through gates.)
    if (!cell_.part) cell_.log.line() << "autostart: the net has no `start` signal; nothing raised\n";
    return;
  }
  cell_.engine->set_signal(static_cast<net::SignalId>(start), true);
  autostart_signal_ = start;
}

void Supervisor::make_room() {
  if (cell_.engine->needs_drain()) write_outbox();
}

void Supervisor::read() {
  while (!cell_.router->drain())
    write_outbox();  // a burst that could overfill the outbox is written out first
}

void Supervisor::write_outbox() {
  // By index: a command that cannot be sent fails, and the engine appends what that raises while this runs.
  for (std::size_t i = 0; i < cell_.engine->outbox().size(); ++i) write(cell_.engine->outbox(), i);
  cell_.engine->clear_outbox();
}

void Supervisor::write(std::span<const engine::EngineEvent> events, std::size_t i) {
  const net::CompiledNet& net = *cell_.net;
  // A failed status raises failed:PLACE right after it: the alarm carries what its device said.
  if (const auto* status = std::get_if<engine::StatusEvent>(&events[i])) {
    ending_ = {status->place, cell_.router->take_ending_message(status->command_seq)};
  } else if (!std::holds_alternative<engine::SignalEvent>(events[i]) &&
             !std::holds_alternative<engine::AlarmEvent>(events[i])) {
    ending_ = {};
  }
  cell_.trace->record(events[i], net, cell_.router->device_of_action(), ending_.message);
  if (cell_.ros) cell_.ros->record(events[i], net, ending_.message);
  cell_.statistics.record(events[i]);
  cell_.journal.record(events, i, *cell_.engine);  // write-ahead: before the command below reaches its device
  std::visit(
      base::Overloaded{
          [&](const engine::FiringEvent& e) {
            if (cell_.log.shows(LogLevel::TRACE)) {
              cell_.log.line(LogLevel::TRACE)
                  << "fire " << net.transition_ids[e.transition] << " (firing " << e.seq << ")";
            }
            cell_.variables->hand_over(e.transition);
            if (cell_.gates) {
              // Fig. 18 across machines: a released value goes ahead of the gates that let another take it.
              for (const auto& [variable, to] : cell_.variables->handovers(e.transition)) {
                if (to == ipc::no_endpoint) cell_.gates->release_variable(variable);
              }
            }
            // Autostart is one start command, not a held switch: once a transition gated by `start` has
            // fired it is lowered again, so a net that returns to waiting for `start` waits.
            for (const auto& g : net.permissive[e.transition]) {
              if (autostart_signal_ >= 0 && g.kind == net::GateKind::SIGNAL && g.index == autostart_signal_) {
                lower_autostart_ = true;
              }
            }
          },
          [&](const engine::CommandEvent& e) {
            // Asked for with --log-commands, each command shows at info; otherwise at debug.
            if (const LogLevel level = cell_.options.log_commands ? LogLevel::INFO : LogLevel::DEBUG;
                cell_.log.shows(level)) {
              const net::ActionBinding& action = net.actions[e.action];
              cell_.log.line(level) << "command " << e.command_seq << " to " << action.device << ": "
                                    << action.command << " (place " << net.place_ids[e.place] << ")\n";
            }
            cell_.router->send(e);
          },
          [&](const engine::AlarmEvent& e) { on_alarm(e); },
          [&](const engine::HoldEvent& e) {
            cell_.log.line() << (e.held ? "BREAK: held before " : "BREAK: continued at ")
                             << net.transition_ids[e.transition] << "\n";
          },
          [](const auto&) {},
      },
      events[i]);
}

void Supervisor::on_alarm(const engine::AlarmEvent& e) {
  ++cell_.alarms;
  const net::CompiledNet& net = *cell_.net;
  const std::string& name = net.signals[e.signal].name;
  // A part judges by the whole cell's net: the branch for an alarm may be another controller's transition.
  const AlarmHandling handling = judge_alarm(cell_.part ? *cell_.whole : net, name, net.place_ids[e.place]);
  const bool ending = static_cast<std::int64_t>(e.place) == ending_.place;
  const std::string& message = cell_.alarm_messages[name] = ending ? ending_.message : std::string();
  cell_.log.line(handling.stop_cell ? LogLevel::ERROR : LogLevel::WARN)
      << "ALARM " << name << " (place " << net.place_ids[e.place]
      << (message.empty() ? "" : ", reason: " + message) << "): " << handling.reason << "\n";
  // Paper Fig. 19: an alarm the net has a branch for is processed by the net, whose own stop signals (places)
  // do what it says; any other alarm stops every active device of the cell, which waits for the operator.
  if (!handling.stop_cell) {
    // Only the device whose command failed is brought to rest (it may have failed mid-motion), so the net's
    // branch starts it from standstill; every other device goes on.
    if (ending && net.signals[e.signal].kind == net::GateKind::FAILED) {
      cell_.router->stop_device_of(e.place, [this](ipc::EndpointId d) { return cell_.fleet->attached(d); });
    }
    return;
  }
  auto& unhandled = cell_.unhandled_alarms;
  if (std::find(unhandled.begin(), unhandled.end(), name) == unhandled.end()) unhandled.push_back(name);
  cell_.log.line(LogLevel::ERROR) << "STOP CELL: every device told to stop"
                                  << (cell_.part ? ", in every controller" : "") << "; "
                                  << (cell_.options.until_idle
                                          ? std::string("the run ends (--until-idle)")
                                          : "nothing fires until `cellnet ack " +
                                                (cell_.part ? cell_.part->cell : cell_.config.cell) + " " + name +
                                                "`")
                                  << "\n";
  stop_all_motion();
  if (cell_.part && cell_.part->stop_cell) cell_.part->stop_cell(name);
}

void Supervisor::hold_for_remote_alarm(const std::string& alarm, const std::string& controller) {
  auto& remote = cell_.remote_alarms;
  if (std::find(remote.begin(), remote.end(), alarm) == remote.end()) remote.push_back(alarm);
  cell_.log.line(LogLevel::ERROR) << "STOP CELL: controller " << controller << " raised unhandled alarm " << alarm
                                  << ": every device told to stop; nothing fires until it is acknowledged\n";
  stop_all_motion();
}

void Supervisor::on_controller_lost(const std::string& controller) {
  const std::string alarm = "controller_lost." + controller;
  auto& remote = cell_.remote_alarms;
  if (std::find(remote.begin(), remote.end(), alarm) == remote.end()) remote.push_back(alarm);
  ++cell_.alarms;
  cell_.log.line(LogLevel::ERROR) << "ALARM " << alarm << ": controller " << controller
                                  << " is lost (its DDS liveliness lapsed); HOLD CELL: every device told to hold "
                                  << "its motion and its command; nothing fires until `cellnet ack "
                                  << cell_.config.cell << " " << alarm << "`\n";
  update_device_hold();
}

void Supervisor::update_device_hold() {
  // Stopping would fail the commands under way, which a net without a branch for it (the carrying cell) could
  // never finish: a lost controller is a pause of the whole cell, and its commands go on where they were.
  const bool wanted = std::any_of(cell_.remote_alarms.begin(), cell_.remote_alarms.end(),
                                  [](const std::string& a) { return a.starts_with("controller_lost."); });
  if (wanted == engine_time_.held()) return;
  if (wanted) {
    engine_time_.hold();
  } else {
    engine_time_.release();
    cell_.log.line() << "CONTINUE: every controller_lost alarm is acknowledged; every device goes on with its "
                        "command\n";
  }
  cell_.router->hold_all_motion(wanted, [this](ipc::EndpointId d) { return cell_.fleet->attached(d); });
}

bool Supervisor::held_by_alarm() const {
  return !cell_.unhandled_alarms.empty() || !cell_.remote_alarms.empty();
}

void Supervisor::emergency_stop(const std::string& by) {
  cell_.log.line(LogLevel::ERROR) << "EMERGENCY STOP (" << by << "): every device told to stop\n";
  stop_all_motion();
}

void Supervisor::stop_all_motion() {
  cell_.router->stop_all_motion([this](ipc::EndpointId d) { return cell_.fleet->attached(d); });
}

void Supervisor::check_peers() {
  for (const auto& event : cell_.fleet->poll()) {
    if (event.kind == ipc::PeerEventKind::LOST) cell_.router->device_lost(event.endpoint, event.reason);
    if (event.kind == ipc::PeerEventKind::ATTACHED) cell_.router->device_attached(event.endpoint);
  }
}

bool Supervisor::quiet() const {
  return cell_.engine->quiescent() && !cell_.engine->any_command_running();
}

bool Supervisor::work_waiting() {
  const StopRequests& requests = stop_requests();
  if (verbs_.tasks_pending() || requests.stop.load() || requests.estop.load()) return true;
  if (cell_.gates && cell_.gates->pending()) return true;
  if (cell_.ros && cell_.ros->pending()) return true;
  for (const auto& d : cell_.fleet->slots()) {
    const auto& channel = cell_.segment->layout().endpoints[d.endpoint];
    if (channel.to_engine.has_message()) return true;
    if (channel.record.state.load(std::memory_order_acquire) ==
        static_cast<std::uint32_t>(ipc::EndpointState::ATTACH_REQUESTED)) {
      peer_check_due_ = true;
      return true;
    }
  }
  return false;
}

void Supervisor::wait_for_work() {
  if (more_to_fire_) return;  // the last pass stopped at its bound, not because the net came to rest
  const auto now = std::chrono::steady_clock::now();
  auto deadline = next_peer_check_;
  if (const double due = cell_.engine->next_deadline(); due >= 0) {
    // A command timeout is counted on the cell clock; the doorbell waits on the wall clock.
    const auto wall = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(due / cell_.clock.scale()));
    deadline = std::min(deadline, now + wall);
  }
  if (cell_.gates && cell_.gates->backlogged()) deadline = std::min(deadline, now + GATE_RETRY_PERIOD);
  cell_.segment->layout().engine_doorbell.wait(ipc::cell_wait_policy, deadline,
                                               [this] { return work_waiting(); });
}

Outcome Supervisor::loop() {
  cell_.started = std::chrono::steady_clock::now();
  Outcome outcome = Outcome::OK;
  for (;;) {
    StopRequests& requests = stop_requests();
    if (requests.stop.load()) {
      cell_.log.line() << "stopping on request\n";
      break;
    }
    if (requests.estop.exchange(false)) emergency_stop("SIGUSR1");
    cell_.beat();
    if (!cell_.part) service_.alive();
    if (const auto now = std::chrono::steady_clock::now(); peer_check_due_ || now >= next_peer_check_) {
      peer_check_due_ = false;
      next_peer_check_ = now + PEER_CHECK_PERIOD;
      check_peers();
      cell_.fleet->respawn_lost();
      cell_.fleet->warn_of_new_counts();
      if (cell_.gates) {
        for (const auto& lost : cell_.gates->take_lost()) on_controller_lost(lost);
        for (const auto& back : cell_.gates->take_rejoined()) {
          const bool held = std::find(cell_.remote_alarms.begin(), cell_.remote_alarms.end(),
                                      "controller_lost." + back) != cell_.remote_alarms.end();
          cell_.log.line() << "controller " << back << " is back: every gate it reads is sent to it again"
                           << (held ? "; `cellnet ack " + cell_.config.cell + " controller_lost." + back +
                                          "` to go on"
                                    : std::string())
                           << "\n";
        }
      }
      if (cell_.part && ::getppid() != cell_.part->launcher) {
        // Nobody would stop this controller, nor see the cell idle: it leaves in order.
        cell_.log.line() << "the split cell's launcher (process " << cell_.part->launcher
                         << ") is gone: stopping\n";
        break;
      }
    }
    // Read: what came in goes into the engine (a reload among the verbs swaps the engine).
    read();
    make_room();
    verbs_.run_tasks();
    update_device_hold();  // (an ack among the verbs ends it)
    engine::Engine& engine = *cell_.engine;
    make_room();
    engine.advance_time(engine_time_.now());
    make_room();
    if (cell_.gates) cell_.gates->apply(engine);
    if (cell_.ros) cell_.ros->apply(engine, *cell_.net, cell_.log);
    // What the inputs raised is written first, so an alarm that stops the cell holds it before anything fires.
    write_outbox();
    // Update, then write: the engine fires and calls no one; what it did is journaled, traced and sent. An
    // unhandled alarm holds the cell until it is acknowledged: inputs still come in, nothing fires.
    std::uint64_t fired = 0;
    // A split cell's reload holds every part between its phases the same way.
    const auto held = [this] { return held_by_alarm() || cell_.reload_held; };
    do {
      if (!held()) fired += engine.run(FIRINGS_PER_PASS - fired);
      write_outbox();
    } while (!held() && engine.blocked_by_outbox() && fired < FIRINGS_PER_PASS);
    more_to_fire_ = fired == FIRINGS_PER_PASS;
    if (cell_.gates) cell_.gates->publish(engine);
    if (cell_.ros) cell_.ros->publish_marking(engine, cell_.net, cell_.log);
    if (lower_autostart_) {
      engine.set_signal(static_cast<net::SignalId>(std::exchange(autostart_signal_, -1)), false);
      lower_autostart_ = false;
    }
    cell_.journal.write_reports(cell_.router->reports(), engine);
    if (!cell_.journal.write_changes(engine, cell_.alarms)) {
      outcome = Outcome::FAULT;
      break;
    }
    // Run until idle, an unhandled alarm ends the run (a part's ends its split cell: the launcher stops the rest).
    if (cell_.options.until_idle && !cell_.unhandled_alarms.empty()) {
      outcome = Outcome::FAULT;
      break;
    }
    // (A part runs until its launcher sees the whole split cell idle.)
    if (cell_.options.until_idle && !cell_.part && quiet()) break;
    wait_for_work();
  }
  if (!cell_.part) service_.stopping();
  write_outbox();
  cell_.fleet->stop();
  cell_.journal.write_reports(cell_.router->reports(), *cell_.engine);
  cell_.journal.stopped(*cell_.engine, cell_.alarms);
  print_summary(outcome);
  return outcome;
}

void Supervisor::print_summary(Outcome outcome) const {
  std::ostringstream out;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - cell_.started).count();
  std::string per_device;
  for (const auto& [d, n] : cell_.router->commands_per_device()) {
    per_device += (per_device.empty() ? "" : ", ") + d + " " + std::to_string(n);
  }
  out << "summary: cell " << cell_.config.cell << ", " << cell_.engine->firings()
      << " firings, commands: " << (per_device.empty() ? "none" : per_device) << ", alarms: " << cell_.alarms
      << ", lost devices: " << cell_.fleet->lost() << ", wall time " << std::fixed << std::setprecision(2)
      << wall << " s (cell clock " << cell_.clock.now() << " s)\n";
  out << "summary: final marking: " << marked_places_text(*cell_.net, cell_.engine->marking()) << "\n";
  cell_.router->reports().print_summary(out);
  cell_.statistics.print_summary(out);
  if (outcome == Outcome::FAULT) {
    std::string names;
    for (const auto& n : cell_.unhandled_alarms) {
      const std::string message = cell_.alarm_message(n);
      names += (names.empty() ? "" : ", ") + n + (message.empty() ? "" : " (reason: " + message + ")");
    }
    out << "summary: unhandled alarm: " << names << "\n";
  }
  cell_.variables->print_summary(out);
  if (const std::uint64_t dropped = cell_.log.dropped(); dropped > 0) {
    out << "summary: " << dropped << " log lines dropped (the log's reader fell behind)\n";
  }
  cell_.log.plain() << out.str();
}

}  // namespace cellnet::runtime::detail
