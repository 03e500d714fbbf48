// SPDX-License-Identifier: Apache-2.0
// The control socket's verbs: what they accept, what they answer, and the engine thread they run on.
#include "supervisor/control_verbs.hpp"

#include <unistd.h>

#include <filesystem>
#include <future>
#include <memory>
#include <set>

#include "cellnet/base/hash.hpp"
#include "cellnet/base/suggest.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "supervisor/choices.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

constexpr auto CONTROL_ANSWER_LIMIT = std::chrono::milliseconds(1500);
// A reload's swap waits longer for the engine thread (the client waits a minute); if even that passes, the
// swap is called off, so the client is never told "busy" about a net that then goes live.
constexpr auto RELOAD_SWAP_LIMIT = std::chrono::milliseconds(20000);

/// A signal's value in a request: `true`, `false` or a number (0 is false); nullopt when `value` is absent.
std::optional<bool> value_of(const json& args) {
  if (!args.contains("value")) return std::nullopt;
  const auto& v = args["value"];
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number()) return v.get<double>() != 0;
  throw ipc::ControlError("malformed_request", "`value` must be true, false or a number");
}

std::string subject_of(const net::CompiledNet& net, const engine::Blocker& b) {
  switch (b.kind) {
    case engine::Blocker::Kind::INPUT_EMPTY:
    case engine::Blocker::Kind::READ_EMPTY:
    case engine::Blocker::Kind::OUTPUT_FULL:
    case engine::Blocker::Kind::WAITING_COMMAND:
      return net.place_ids[b.index];
    case engine::Blocker::Kind::CHOICE_PENDING:
      return net.transition_ids[b.index];
    case engine::Blocker::Kind::PERMISSIVE_FALSE:
    case engine::Blocker::Kind::INHIBITIVE_TRUE:
    case engine::Blocker::Kind::FORCED:
      break;
  }
  // A gate: a signal, or (place:P) a place; the text quotes it exactly.
  const auto open = b.text.find('\'');
  const auto close = open == std::string::npos ? open : b.text.find('\'', open + 1);
  return close == std::string::npos ? std::string{} : b.text.substr(open + 1, close - open - 1);
}

/// `why`: {"transition", "enabled", "clauses": [{"clause", "subject", "text"}]}.
json why_json(const engine::Engine& engine, const std::string& transition) {
  const net::CompiledNet& net = engine.net();
  const auto t = net.find_transition(transition);
  if (t < 0) {
    throw ipc::ControlError("no_such_transition", "net '" + net.name + "' has no transition '" + transition +
                                                      "'" +
                                                      base::did_you_mean(transition, net.transition_ids));
  }
  json clauses = json::array();
  for (const auto& b : engine.why(static_cast<net::TransitionId>(t))) {
    clauses.push_back({{"clause", to_string(b.kind)}, {"subject", subject_of(net, b)}, {"text", b.text}});
  }
  return {{"transition", transition},
          {"enabled", engine.enabled(static_cast<net::TransitionId>(t))},
          {"clauses", clauses}};
}

/// What an endpoint (or the sum of a cell's) counted of what went wrong without stopping anything.
json counters_json(const ipc::EndpointCounters& counters) {
  return {{"signals_dropped", counters.signals_dropped},
          {"samples_dropped", counters.samples_dropped},
          {"malformed_frames", counters.malformed_frames},
          {"refused_messages", counters.refused_messages}};
}

/// The forces of the engine: [{"signal", "value", "held"}], held being the value a release restores.
json forces_json(const engine::Engine& engine) {
  const net::CompiledNet& net = engine.net();
  json out = json::array();
  for (net::SignalId s = 0; s < net.signals.size(); ++s) {
    if (!engine.forced(s)) continue;
    out.push_back({{"signal", net.signals[s].name}, {"value", engine.signal(s)}, {"held", engine.held(s)}});
  }
  return out;
}

}  // namespace

json ControlVerbs::post(std::function<json()> task) {
  return post(std::move(task), CONTROL_ANSWER_LIMIT);
}

json ControlVerbs::post(std::function<json()> task, std::chrono::milliseconds limit) {
  auto packaged = std::make_shared<std::packaged_task<json()>>(std::move(task));
  auto answer = packaged->get_future();
  {
    std::lock_guard lock(tasks_mutex_);
    tasks_.push([packaged] { (*packaged)(); });
  }
  tasks_pending_.store(true, std::memory_order_release);
  cell_.segment->layout().engine_doorbell.ring();
  if (answer.wait_for(limit) != std::future_status::ready)
    throw ipc::ControlError("busy", "the engine did not answer in time");
  return answer.get();
}

void ControlVerbs::run_tasks() {
  std::queue<std::function<void()>> tasks;
  tasks_pending_.store(false, std::memory_order_relaxed);
  {
    std::lock_guard lock(tasks_mutex_);
    std::swap(tasks, tasks_);
  }
  for (; !tasks.empty(); tasks.pop()) {
    if (cell_.engine->needs_drain()) hooks_.write_outbox();  // a verb's change must find room in the outbox
    tasks.front()();
  }
}

net::SignalId ControlVerbs::signal_named(const json& args, const char* key, bool external_only) const {
  if (!args.contains(key) || !args[key].is_string()) {
    throw ipc::ControlError("malformed_request", std::string("expected {\"") + key + "\": NAME}");
  }
  const std::string name = args[key];
  const net::CompiledNet& net = *cell_.net;
  const auto id = net.find_signal(name);
  if (id < 0 || (external_only && net.signals[static_cast<std::size_t>(id)].kind != net::GateKind::SIGNAL)) {
    throw ipc::ControlError("no_such_signal", "the net of cell '" + cell_.config.cell + "' has no " +
                                                  (external_only ? "external " : "") + "signal '" + name +
                                                  "'");
  }
  return static_cast<net::SignalId>(id);
}

json ControlVerbs::status_json() const {
  const net::CompiledNet& net = *cell_.net;
  const engine::Engine& engine = *cell_.engine;
  json marking = json::object();
  for (net::PlaceId p = 0; p < net.place_count(); ++p) marking[net.place_ids[p]] = engine.marking()[p];
  json devices = json::array();
  ipc::EndpointCounters cell_counters;
  for (const auto& slot : cell_.fleet->slots()) {
    const ipc::EndpointCounters counters = cell_.segment->layout().endpoints[slot.endpoint].counters();
    cell_counters += counters;
    json current = nullptr;
    if (const auto command = cell_.router->command_of(slot.endpoint)) {
      const auto& action = net.actions[static_cast<std::size_t>(net.place_action[command->first])];
      current = {
          {"place", net.place_ids[command->first]}, {"command", action.command}, {"seq", command->second}};
    }
    devices.push_back({{"name", slot.name},
                       {"mode", slot.mode == DeviceMode::PROCESS ? "process" : "in_process"},
                       {"pid", slot.pid > 0 ? slot.pid : getpid()},
                       {"state", cell_.fleet->attached(slot.endpoint) ? "attached" : "lost"},
                       {"command", current},
                       {"counters", counters_json(counters)}});
  }
  json alarms = json::array();
  const auto& unhandled = cell_.unhandled_alarms;
  for (net::SignalId s = 0; s < net.signals.size(); ++s) {
    if (!net.is_alarm(s) || !engine.signal(s)) continue;
    const std::string& name = net.signals[s].name;
    alarms.push_back({{"name", name},
                      {"message", cell_.alarm_message(name)},
                      {"handled", std::find(unhandled.begin(), unhandled.end(), name) == unhandled.end()}});
  }
  const NetIdentity& id = cell_.identity;
  return {
      {"cell", cell_.config.cell},
      {"net",
       {{"name", id.name},
        {"file", id.file},
        {"hash", base::to_hex(id.hash)},
        {"generation", id.generation}}},
      {"marking", marking},
      {"devices", devices},
      {"alarms", alarms},
      {"forces", forces_json(engine)},
      {"choices", choices_json(pending_choices(engine))},
      {"held_by_alarms",
       [&] {
         json held = json(unhandled);
         for (const auto& a : cell_.remote_alarms) held.push_back(a);
         return held;
       }()},
      {"unknown_signals", cell_.router->unknown_signals()},
      {"counters",
       [&] {
         json counters = counters_json(cell_counters);
         counters["log_lines_dropped"] = cell_.log.dropped();
         return counters;
       }()},
      {"firings", engine.firings()},
      {"reports", cell_.router->reports().reports_json()},
      {"samples", cell_.router->reports().samples_json()},
      {"stats", cell_.statistics.to_json(engine.now())},
      {"uptime_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - cell_.started).count()},
      {"split", split_json()}};
}

json ControlVerbs::split_json() const {
  // The launcher sees the cell idle when every part is and the sums match: nothing in flight.
  if (!cell_.part) return nullptr;
  const GateSeam& gates = *cell_.gates;
  return {{"cell", cell_.part->cell},
          {"controller", gates.label()},
          {"idle", hooks_.quiet() && !gates.pending() && !gates.backlogged()},
          {"gates_sent", gates.sent()},
          {"gates_received", gates.received()}};
}

json ControlVerbs::signal_verb(const json& args) {
  engine::Engine& engine = *cell_.engine;
  if (args.contains("name") && args["name"] == "estop") {
    const bool on = value_of(args).value_or(true);
    estop_ = on;
    if (on) hooks_.emergency_stop("operator");
    if (auto s = cell_.net->find_signal("estop"); s >= 0)
      engine.set_signal(static_cast<net::SignalId>(s), on);
    return json{{"signal", "estop"}, {"value", on}};
  }
  const net::SignalId s = signal_named(args, "name", true);
  if (cell_.net->is_derived(s)) {
    const auto& derived = cell_.net->derived[static_cast<std::size_t>(cell_.net->derived_of[s])];
    throw ipc::ControlError("derived_signal", "signal '" + derived.name + "' is derived (" + derived.text +
                                                  "): set its inputs, or --force it");
  }
  const bool value = value_of(args).value_or(true);
  engine.set_signal(s, value);
  // A forced signal keeps its forced value; the write waits for the release.
  return json{{"signal", cell_.net->signals[s].name}, {"value", value}, {"held", engine.forced(s)}};
}

void ControlVerbs::register_verbs() {
  ipc::ControlServer& server = *cell_.server;
  server.register_verb("status", [this](const json&) { return post([this] { return status_json(); }); });
  register_operator_verb(
      "signal", [this](const json& args) { return post([this, args] { return signal_verb(args); }); });
  register_live_ops_verbs();
  register_operator_verb("ack",
                         [this](const json& args) { return post([this, args] { return ack_verb(args); }); });
  register_operator_verb("choose", [this](const json& args) {
    if (!args.contains("transition") || !args["transition"].is_string()) {
      throw ipc::ControlError("malformed_request", R"(expected {"transition": NAME})");
    }
    return post([this, args] { return choose_verb(args["transition"].get<std::string>()); });
  });
  // A split cell's launcher passes on another controller's unhandled alarm (paper Fig. 19).
  server.register_verb("stop_devices", [this](const json& args) {
    return post([this, args] {
      const std::string alarm = args.value("alarm", "");
      if (alarm.empty()) throw ipc::ControlError("malformed_request", R"(expected {"alarm": NAME})");
      hooks_.remote_alarm(alarm, args.value("controller", ""));
      return json{{"stopped", cell_.config.cell}};
    });
  });
  // Immutable after start, so answered on the server's thread: what a `cellnet device` process needs.
  server.register_verb("device_info", [this](const json& args) {
    const std::string name = args.value("name", "");
    const CellConfig& config = cell_.config;
    for (const auto& d : cell_.fleet->slots()) {
      if (d.name != name) continue;
      json info{{"endpoint", d.endpoint},
                  {"plugin", d.plugin},
                  {"params", d.params},
                  {"plugin_dirs", config.plugin_dirs},
                  {"clock_origin_ns", cell_.clock.origin_ns()},
                  {"time_scale", cell_.clock.scale()},
                  {"step_period_s", config.limits.step_period_s},
                  {"heartbeat_s", config.limits.heartbeat_s},
                  {"config", config.file}};
      if (cell_.part) {
        // A part's devices share the split cell's variables, in the whole cell's segment, as their ids there.
        info["variables_cell"] = cell_.part->cell;
        info["variable_holder"] = cell_.variables->holder_id(d.name);
      }
      return info;
    }
    throw ipc::ControlError("no_such_device", "cell '" + config.cell + "' has no device '" + name + "'");
  });
  register_trace_verbs();
  register_lifecycle_verbs();
  register_teach_verbs();
}

void ControlVerbs::require_teach() const {
  if (!cell_.config.allow_teach) {
    throw ipc::ControlError("teach_not_allowed", "cell '" + cell_.config.cell + "' does not allow teach-in (" +
                                                     cell_.config.file + " needs `allow_teach: true`)");
  }
}

json ControlVerbs::teach_verb(const json& args) {
  const CellConfig& config = cell_.config;
  require_teach();
  const std::string name = args.value("device", "");
  const auto device = cell_.router->device_named(name);
  if (!device) throw ipc::ControlError("no_such_device", "cell '" + config.cell + "' has no device '" + name + "'");
  const auto e = cell_.net->find_signal("estop");
  if (estop_ || (e >= 0 && cell_.engine->signal(static_cast<net::SignalId>(e)))) {
    throw ipc::ControlError("estop", "the emergency stop of cell '" + config.cell + "' is on: nothing moves");
  }
  if (!cell_.fleet->attached(static_cast<ipc::EndpointId>(*device))) {
    throw ipc::ControlError("device_lost", "device '" + name + "' is not attached");
  }
  if (const auto running = cell_.router->command_of(static_cast<ipc::EndpointId>(*device))) {
    throw ipc::ControlError("device_busy", "device '" + name + "' runs the net's command of place " +
                                               cell_.net->place_ids[running->first] + "; teach it when idle");
  }
  const std::string command = args.value("command", "");
  if (command.empty()) throw ipc::ControlError("malformed_request", R"(expected {"device": NAME, "command": C})");
  const std::string program = args.value("program", "");
  const std::string positions = args.value("positions", "");
  std::map<std::string, std::string> params;
  if (const auto it = args.find("params"); it != args.end() && it->is_object()) {
    for (const auto& [k, v] : it->items()) params[k] = v.is_string() ? v.get<std::string>() : v.dump();
  }
  const std::string wire_params = ipc::encode_params(params);
  const auto seq = cell_.router->send_outside(*device, ipc::Command{0, "teach", command, program, positions, wire_params});
  if (seq == 0) throw ipc::ControlError("busy", "device '" + name + "' takes no command now (its ring is full)");
  cell_.log.line() << "teach: " << name << " " << command << (params.empty() ? "" : " " + json(params).dump())
                   << " (outside the net)\n";
  return json{{"seq", seq}};
}

void ControlVerbs::register_teach_verbs() {
  // `teach` sends a device a command outside the net; `teach_status` says how it stands and where the device
  // is (its last `pose` and `joints` samples).
  ipc::ControlServer& server = *cell_.server;
  server.register_verb("teach", [this](const json& args) { return post([this, args] { return teach_verb(args); }); });
  server.register_verb("teach_status", [this](const json& args) {
    return post([this, args] {
      require_teach();
      const std::string name = args.value("device", "");
      if (!cell_.router->device_named(name)) {
        throw ipc::ControlError("no_such_device", "cell '" + cell_.config.cell + "' has no device '" + name + "'");
      }
      json out{{"device", name}};
      if (args.contains("seq")) {
        const auto result = cell_.router->outside_result(args["seq"].get<std::uint64_t>());
        if (!result) throw ipc::ControlError("no_such_command", "no command outside the net with that seq");
        out["ended"] = result->ended;
        out["done"] = result->done;
        out["message"] = result->message;
      }
      // The position files the net's action places of this device use: where `cellnet teach` writes by default.
      std::set<std::string> position_files;
      for (const auto& action : cell_.net->actions) {
        if (action.device == name && !action.positions.empty()) position_files.insert(action.positions);
      }
      out["position_files"] = position_files;
      for (const char* sample : {"pose", "joints"}) {
        const auto* values = cell_.router->reports().last_values(name, sample);
        out[sample] = values ? json(*values) : json(nullptr);
      }
      return out;
    });
  });
}

void ControlVerbs::register_operator_verb(const std::string& verb,
                                          std::function<json(const json& args)> handler) {
  cell_.server->register_verb(verb, [this, verb, handler = std::move(handler)](const json& args) {
    if (args.is_object() && args.contains("client") && args["client"].is_string()) {
      json asked = args;
      asked.erase("client");
      asked.erase("text");  // a reload's net text: the path names it
      cell_.log.line() << "OPERATOR " << verb << " " << asked.dump() << " from "
                       << args["client"].get<std::string>() << "\n";
    }
    return handler(args);
  });
}

void ControlVerbs::register_lifecycle_verbs() {
  // `identify` and `stop`: what `cellnet list` and `cellnet stop` ask.
  ipc::ControlServer& server = *cell_.server;
  server.register_verb("identify", [this](const json&) {
    return post([this] {
      const NetIdentity& id = cell_.identity;
      return json{{"cell", cell_.config.cell},
                  {"pid", getpid()},
                  {"config", cell_.config.file},
                  {"net", {{"name", id.name}, {"file", id.file}, {"generation", id.generation}}},
                  {"uptime_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - cell_.started).count()},
                  {"part_of", cell_.part ? json(cell_.part->cell) : json(nullptr)},
                  {"parts", json::array()}};
    });
  });
  server.register_verb("stop", [this](const json&) {
    stop_requests().stop.store(true);
    cell_.segment->layout().engine_doorbell.ring();  // a sleeping engine sees the request at once
    return json{{"stopping", cell_.config.cell}, {"pid", getpid()}};
  });
}

void ControlVerbs::register_live_ops_verbs() {
  ipc::ControlServer& server = *cell_.server;
  register_operator_verb("force", [this](const json& args) {
    return post([this, args] {
      const net::SignalId s = signal_named(args, "name", false);
      const auto value = value_of(args);
      if (!value) throw ipc::ControlError("malformed_request", "`value` must be true, false or a number");
      cell_.engine->force(s, *value);
      cell_.log.line() << "FORCE " << cell_.net->signals[s].name << " = " << (*value ? 1 : 0) << "\n";
      return json{{"signal", cell_.net->signals[s].name}, {"value", *value}, {"held", cell_.engine->held(s)}};
    });
  });
  register_operator_verb("release", [this](const json& args) {
    return post([this, args] {
      const net::SignalId s = signal_named(args, "name", false);
      engine::Engine& engine = *cell_.engine;
      const std::string& name = cell_.net->signals[s].name;
      if (!engine.release(s)) throw ipc::ControlError("not_forced", "signal '" + name + "' is not forced");
      cell_.log.line() << "RELEASE " << name << " (now " << (engine.signal(s) ? 1 : 0) << ")\n";
      return json{{"signal", name}, {"value", engine.signal(s)}};
    });
  });
  server.register_verb("why", [this](const json& args) {
    if (!args.contains("transition") || !args["transition"].is_string()) {
      throw ipc::ControlError("malformed_request", R"(expected {"transition": NAME})");
    }
    return post([this, args] { return why_json(*cell_.engine, args["transition"].get<std::string>()); });
  });
  register_operator_verb("reload", [this](const json& args) { return reload_verb(args); });
  if (cell_.part) {
    cell_.server->register_verb("split_reload", [this](const json& args) { return split_reload_verb(args); });
  }
}

json ControlVerbs::ack_verb(const json& args) {
  if (!args.contains("alarm") || !args["alarm"].is_string()) {
    throw ipc::ControlError("malformed_request", R"(expected {"alarm": NAME})");
  }
  const std::string name = args["alarm"];
  // Another controller's alarm this part holds for is acknowledged here too (the split cell's `ack` reaches all).
  auto& remote = cell_.remote_alarms;
  const bool held_for = std::find(remote.begin(), remote.end(), name) != remote.end();
  remote.erase(std::remove(remote.begin(), remote.end(), name), remote.end());
  const auto id = cell_.net->find_signal(name);
  if (id < 0 && held_for) return json{{"acknowledged", name}};
  const net::SignalId s = signal_named(args, "alarm", false);
  if (!cell_.engine->acknowledge(s) && !held_for) {
    throw ipc::ControlError("not_raised", "alarm '" + name + "' is not raised");
  }
  auto& unhandled = cell_.unhandled_alarms;
  unhandled.erase(std::remove(unhandled.begin(), unhandled.end(), name), unhandled.end());
  return json{{"acknowledged", name}};
}

json ControlVerbs::choose_verb(const std::string& transition) {
  hooks_.write_outbox();  // what came in before the choice is traced and journaled before it
  const PendingChoice settled = choose(*cell_.engine, transition);
  const net::CompiledNet& net = *cell_.net;
  const auto t = static_cast<net::TransitionId>(net.find_transition(transition));
  const auto place = net.find_place(settled.conflict);
  cell_.trace->write(TraceKind::CHOICE, t, {place < 0 ? UINT64_MAX : static_cast<std::uint64_t>(place)});
  cell_.journal.chose(t, settled.conflict, *cell_.engine);
  std::string others;
  for (const auto& c : settled.candidates) {
    if (c != transition) others += (others.empty() ? "" : ", ") + c;
  }
  cell_.log.line() << "CHOICE " << transition << " (conflict at " << settled.conflict << ", not "
                   << (others.empty() ? "-" : others) << ")\n";
  return json{{"chosen", transition}, {"conflict", settled.conflict}, {"candidates", settled.candidates}};
}

json ControlVerbs::reload_verb(const json& args) {
  // Loading and analysing happen here, on the server's thread, so the engine keeps firing meanwhile; only the
  // swap itself is posted to the engine thread, where it falls between two firings.
  if (cell_.part && cell_.part->reload_alone) {
    // No launcher: this part walks every part of the split cell through the phases (the others over DDS). A
    // controller this one holds as lost could take no phase: refused at once rather than after the timeouts.
    const json lost = post([this] {
      json names = json::array();
      for (const auto& a : cell_.remote_alarms) {
        if (a.starts_with("controller_lost.")) names.push_back(a);
      }
      return names;
    });
    if (!lost.empty()) {
      const std::string alarm = lost[0];
      throw ipc::ControlError("refused", "split cell '" + cell_.part->cell + "' keeps its net: controller " +
                                             alarm.substr(std::string("controller_lost.").size()) +
                                             " is lost (`" + alarm + "` is raised here), and a reload needs every "
                                             "controller; no controller swapped (ack the alarm once it is back)");
    }
    return cell_.part->reload_alone(args, [this](const json& request) {
      try {
        return json{{"ok", true}, {"result", split_reload_verb(request.value("args", json::object()))}};
      } catch (const ipc::ControlError& e) {
        return ipc::control_error_answer(e.code(), e.what());
      }
    });
  }
  if (cell_.part) {
    throw ipc::ControlError(
        "refused", "cell '" + cell_.config.cell + "' is one controller of split cell '" + cell_.part->cell +
                       "': reload the split cell (`cellnet reload " + cell_.part->cell +
                       " NET`), which swaps every controller's part at one point or none");
  }
  auto prepared =
      std::make_shared<PreparedReload>(prepare_reload(args, cell_.config.cell, cell_.device_names()));
  auto called_off = std::make_shared<std::atomic<bool>>(false);
  auto started = std::make_shared<std::atomic<bool>>(false);
  try {
    return post(
        [this, prepared, called_off, started] {
          started->store(true);
          if (called_off->load()) throw ipc::ControlError("busy", "called off");
          hooks_.write_outbox();  // the old engine's events name the old net's places
          return swap_net(cell_, *prepared);
        },
        RELOAD_SWAP_LIMIT);
  } catch (const ipc::ControlError& e) {
    called_off->store(true);
    if (e.code() == "busy" && started->load()) {
      throw ipc::ControlError("busy",
                              "the engine was slow to swap; check `cellnet status` for the net it runs");
    }
    throw;
  }
}

json ControlVerbs::split_reload_verb(const json& args) {
  const std::string phase = args.value("phase", "");
  if (phase == "prepare") return part_reload_.prepare(args);  // here: the engine fires on meanwhile
  if (phase == "hold") return post([this] { return part_reload_.hold(); });
  if (phase == "census") return post([this] { return part_reload_.census(); });
  if (phase == "check") return post([this] { return part_reload_.check(); });
  if (phase == "commit") return post([this] { return part_reload_.commit(); }, RELOAD_SWAP_LIMIT);
  if (phase == "send") return post([this] { return part_reload_.send(); });
  if (phase == "release") return post([this] { return part_reload_.release(); });
  if (phase == "abort") return post([this] { return part_reload_.abort(); });
  throw ipc::ControlError("malformed_request",
                          R"(expected {"phase": "prepare|hold|census|check|commit|send|release|abort", ...})");
}

namespace {

/// The macro places the net was expanded from, with the places and transitions (indices) named inside each.
json macros_json(const net::CompiledNet& net) {
  json out = json::array();
  for (const auto& id : net.macros) {
    const std::string prefix = id + "/";
    const auto members = [&](const std::vector<std::string>& ids) {
      json in = json::array();
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i].starts_with(prefix)) in.push_back(i);
      }
      return in;
    };
    out.push_back({{"id", id}, {"places", members(net.place_ids)}, {"transitions", members(net.transition_ids)}});
  }
  return out;
}

}  // namespace

json ControlVerbs::net_json() const {
  // What `cellnet trace` needs to name the events of the trace ring: the net's tables, and (taken on the
  // engine thread, the ring's one writer) the marking together with the ring position it belongs to.
  const net::CompiledNet& net = *cell_.net;
  const engine::Engine& engine = *cell_.engine;
  const auto device_of_action = cell_.router->device_of_action();
  json places = json::array();
  for (net::PlaceId p = 0; p < net.place_count(); ++p) {
    const auto action = net.place_action[p];
    places.push_back(
        {{"id", net.place_ids[p]},
         {"initial", net.initial[p]},
         {"device",
          action < 0 ? -1 : static_cast<std::int64_t>(device_of_action[static_cast<std::size_t>(action)])},
         {"command", action < 0 ? "" : net.actions[static_cast<std::size_t>(action)].command}});
    if (const auto& at = net.place_position[p]) places.back()["position"] = {at->x, at->y};
  }
  auto arcs = [](const std::vector<net::WeightedPlace>& list) {
    json out = json::array();
    for (const auto& a : list) out.push_back({a.place, a.weight});
    return out;
  };
  json transitions = json::array();
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    transitions.push_back(
        {{"id", net.transition_ids[t]}, {"in", arcs(net.inputs[t])}, {"out", arcs(net.outputs[t])}});
    if (const auto& at = net.transition_position[t]) transitions.back()["position"] = {at->x, at->y};
  }
  json signals = json::array();
  static constexpr const char* kinds[] = {"signal", "place", "done", "failed", "timeout"};
  for (net::SignalId s = 0; s < net.signals.size(); ++s) {
    const auto& info = net.signals[s];
    signals.push_back({{"name", info.name},
                       {"kind", kinds[static_cast<int>(info.kind)]},
                       {"alarm", net.is_action_alarm(s)}});
  }
  json devices = json::array();
  for (const auto& d : cell_.fleet->slots()) devices.push_back(d.name);
  json marking = json::array();
  for (net::PlaceId p = 0; p < net.place_count(); ++p) marking.push_back(engine.marking()[p]);
  return {{"cell", cell_.config.cell},
          {"macros", macros_json(net)},
          {"net",
           {{"name", net.name},
            {"file", std::filesystem::absolute(net.file).string()},
            {"hash", base::to_hex(cell_.identity.hash)},
            {"generation", cell_.identity.generation},
            {"cycle", cycle_of(net)}}},
          {"config", std::filesystem::absolute(cell_.config.file).string()},
          {"samples", cell_.router->reports().samples_json()},
          {"places", places},
          {"transitions", transitions},
          {"signals", signals},
          {"devices", devices},
          {"clock_origin_ns", cell_.clock.origin_ns()},
          {"time_scale", cell_.clock.scale()},
          {"allow_breakpoints", cell_.config.allow_breakpoints},
          {"held", engine.held() < 0 ? json(nullptr)
                                     : json(net.transition_ids[static_cast<std::size_t>(engine.held())])},
          {"marking", marking},
          {"firings", engine.firings()},
          {"trace",
           {{"written", cell_.segment->layout().trace.written()},
            {"capacity", cell_.segment->layout().trace.capacity()}}}};
}

void ControlVerbs::require_breakpoints() const {
  if (!cell_.config.allow_breakpoints) {
    throw ipc::ControlError("breakpoints_not_allowed",
                            "cell '" + cell_.config.cell + "' does not allow breakpoints (" +
                                cell_.config.file + " needs `allow_breakpoints: true`)");
  }
}

void ControlVerbs::register_trace_verbs() {
  // `net`, `break` and `continue`: the tracer's verbs. They run on the engine thread, between two firings.
  ipc::ControlServer& server = *cell_.server;
  server.register_verb("net", [this](const json&) { return post([this] { return net_json(); }); });
  register_operator_verb("break", [this](const json& args) {
    return post([this, args] {
      require_breakpoints();
      const std::string name = args.value("transition", "");
      const auto t = cell_.net->find_transition(name);
      if (t < 0) {
        throw ipc::ControlError("no_such_transition", "the net of cell '" + cell_.config.cell +
                                                          "' has no transition '" + name + "'");
      }
      const bool on = args.value("on", true);
      engine::Engine& engine = *cell_.engine;
      engine.set_breakpoint(static_cast<net::TransitionId>(t), on);
      // Removing the breakpoint the engine holds at must not leave it held with nobody to continue it.
      if (!on && engine.held() == t) engine.resume();
      return json{{"transition", name}, {"on", on}};
    });
  });
  register_operator_verb("continue", [this](const json&) {
    return post([this] {
      require_breakpoints();
      const auto held = cell_.engine->held();
      if (held < 0 || !cell_.engine->resume()) {
        throw ipc::ControlError("not_held",
                                "the engine of cell '" + cell_.config.cell + "' is not held at a breakpoint");
      }
      return json{{"continued", cell_.net->transition_ids[static_cast<std::size_t>(held)]}};
    });
  });
}

}  // namespace cellnet::runtime::detail
