// SPDX-License-Identifier: Apache-2.0
// A cell's bootstrap, in the order it happens: the net, the segment, the plugins, the engine and its
// services.
#include "supervisor/cell_assembly.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <string_view>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/net/identity.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/plugin_host/plugin_library.hpp"
#include "device/run_objects.hpp"
#include "supervisor/control_access.hpp"

namespace cellnet::runtime::detail {
namespace {

/// The net the cell runs, compiled and checked against its devices.
bool check_net(Cell& cell) {
  const std::string net_file = cell.journal.net_file(cell.options.resume);
  if (cell.part) {
    cell.whole = cell.part->whole;
    cell.net = net::compile(*cell.part->net);
    cell.identity = NetIdentity{cell.net->name, net_file, net::content_hash(*cell.part->net), 0};
  } else {
    auto loaded = net::load_net(net_file);
    if (!loaded.ok()) {
      cell.err << base::format_compiler_style(loaded.diagnostics);
      return false;
    }
    cell.net = net::compile(*loaded.net);
    cell.identity = NetIdentity{cell.net->name, net_file, net::content_hash(*loaded.net), 0};
  }
  bool ok = true;
  // A part's mirror places keep the actions of devices other controllers host.
  for (const auto& line : unknown_devices(*cell.net, cell.config.cell, cell.device_names())) {
    cell.err << line << "\n";
    ok = false;
  }
  if (cell.config.devices.size() > ipc::max_endpoints) {
    cell.err << base::format_compiler_style({{cell.config.file}, std::to_string(cell.config.devices.size()) +
                                                                     " devices; a cell serves at most " +
                                                                     std::to_string(ipc::max_endpoints)})
             << "\n";
    ok = false;
  }
  for (const auto& d : unknown_writers(*cell.net, cell.config.devices, cell.config.cell)) {
    cell.err << base::format_compiler_style(d) << "\n";
    ok = false;
  }
  return ok && (!cell.options.resume ||
                cell.journal.read_for_resume(*cell.net, cell.options.resume_intact, cell.clock));
}

/// The cell's shared memory (a stale one taken over on resume), its trace and its shared variables.
bool make_segment(Cell& cell) {
  const CellConfig& config = cell.config;
  const auto mode = static_cast<unsigned>(std::stoul(config.segment_mode, nullptr, 8));
  static_assert(ipc::max_trace_ring_events == 65536, "cell_config.cpp checks trace.ring_events against it");
  auto segment = ipc::CellSegment::create(
      {ipc::segment_name(config.cell), config.cell, mode, cell.options.resume, config.trace_ring_events});
  if (!segment) {
    cell.err << base::format_compiler_style({{config.file}, "cell '" + config.cell + "': " + segment.error().message})
             << "\n";
    return false;
  }
  cell.segment = std::make_unique<ipc::CellSegment>(std::move(segment.value()));
  // A fresh start begins with fresh plugin run objects (the simulated world); a resume keeps the parts where they
  // are. (A split cell's launcher does it once for all its controllers.)
  if (!cell.options.resume && !cell.part) remove_run_objects(config.cell);
  if (!cell.segment->origin_note().empty()) cell.log.line() << cell.segment->origin_note() << "\n";
  cell.trace = std::make_unique<CellTrace>(cell.options.trace_ring ? &cell.segment->layout().trace : nullptr,
                                           config.cell);
  // A split cell's controllers share the cell's variables, declared by the whole net.
  cell.variables =
      std::make_unique<CellVariables>(cell.part ? *cell.part->variables : cell.segment->layout().variables,
                                      cell.cell_devices(), cell.part ? cell.part->whole : nullptr);
  std::string error;
  if (!cell.variables->define(*cell.net, error)) {
    cell.err << error << "\n";
    return false;
  }
  return true;
}

/// Where a device's refusal of its configuration points: the line of the parameter it names as
/// `parameter 'KEY'` (the SDK's wording), else the device's entry.
base::SourceLocation refusal_location(const DeviceConfig& device, const std::string& error) {
  static constexpr std::string_view marker = "parameter '";
  const auto start = error.find(marker);
  if (start == std::string::npos) return device.where;
  const auto key_start = start + marker.size();
  const auto key_end = error.find('\'', key_start);
  if (key_end == std::string::npos) return device.where;
  const auto key = device.param_where.find(error.substr(key_start, key_end - key_start));
  return key == device.param_where.end() ? device.where : key->second;
}

/// One slot per device: its plugin found and opened; an in-process device configured on its host.
bool load_plugins(Cell& cell, std::vector<DeviceSlot>& slots) {
  const CellConfig& config = cell.config;
  for (std::size_t i = 0; i < config.devices.size(); ++i) {
    const DeviceConfig& d = config.devices[i];
    auto refuse = [&](const std::string& why) {
      cell.err << base::format_compiler_style(base::Diagnostic{d.where, why}) << "\n";
      return false;
    };
    auto where = plugin::resolve_plugin(d.plugin, std::filesystem::path(config.file).parent_path().string(),
                                        config.plugin_dirs);
    if (!where.error.empty()) return refuse("device '" + d.name + "': " + where.error);
    auto library = plugin::open_plugin(where.path);
    if (!library.library) return refuse("device '" + d.name + "': " + library.error);
    // Against the table the plugin declares, before any device is made: the keys still have their lines.
    const auto problems = plugin::check_device_params(*library.library, d.params);
    for (const auto& problem : problems) {
      const auto key = d.param_where.find(problem.key);
      cell.err << base::format_compiler_style(base::Diagnostic{key == d.param_where.end() ? d.where : key->second,
                                                "device '" + d.name + "': " + problem.message})
               << "\n";
    }
    if (!problems.empty()) return false;
    DeviceSlot slot;
    slot.name = d.name;
    slot.endpoint = static_cast<ipc::EndpointId>(i);
    slot.mode = d.mode;
    slot.plugin = where.path;
    slot.params = d.params;
    for (const auto& [k, v] : config.world) slot.params.emplace("world." + k, v);
    slot.params.emplace("backend", d.backend);
    // Every device may need these: the world's name, and the folder its relative files are named from.
    slot.params.emplace("cell", cell.part ? cell.part->cell : config.cell);
    slot.params.emplace("config_dir", std::filesystem::absolute(config.file).parent_path().string());
    if (d.mode == DeviceMode::PROCESS) {
      // Checked here so a bad plugin stops the cell before anything starts; the device process opens its own.
      if (cell.options.device_program.empty())
        return refuse("device '" + d.name + "': mode `process` needs the cellnet program");
    } else {
      slot.host = std::make_unique<DeviceHost>(d.name, std::move(library.library), slot.params, *cell.segment,
                                               slot.endpoint, cell.clock, config.limits.step_period_s);
      if (cell.part) slot.host->use_variables(cell.variables->table(), cell.variables->holder_id(d.name));
      if (auto error = slot.host->configure(); !error.empty()) {
        cell.err << base::format_compiler_style(base::Diagnostic{refusal_location(d, error), error}) << "\n";
        return false;
      }
    }
    slots.push_back(std::move(slot));
  }
  return true;
}

/// Resume: the router's restored commands and counts, the alarms, and the log line that says where the cell
/// goes on.
void restore_bookkeeping(Cell& cell) {
  const JournalImage& image = *cell.journal.resumed();
  const net::CompiledNet& net = *cell.net;
  cell.router->restore_commands();
  // A part's variables live in the split cell's segment, which kept its holders (the others went on running).
  if (!cell.part) cell.variables->restore_holders(cell.engine->marking());
  cell.router->restore_counts(image.commands_per_device);
  cell.router->restore_reports(image.reports);
  cell.alarms = image.alarms;
  for (net::SignalId s = 0; s < net.signals.size(); ++s) {
    if (cell.engine->signal(s) && net.is_alarm(s) && net.signal_touches[s].empty()) {
      cell.unhandled_alarms.push_back(net.signals[s].name);
    }
  }
  cell.log.line() << "resumed from journal " << cell.config.journal << " (" << image.records << " records"
                  << (image.clean_stop ? ", ended by an orderly stop" : "")
                  << "): " << image.engine.firing_seq
                  << " firings, marking: " << marked_places_text(net, image.engine.tokens)
                  << ", running commands: " << cell.engine->running_commands().size() << "\n";
}

/// `ros: {topics: true}`: the ROS 2 topics, once the `ros_writable` signals are found in the (whole) net.
bool open_ros_topics(Cell& cell) {
  const auto refusals = ros_writable_refusals(cell.config.ros, cell.part ? *cell.part->whole : *cell.net);
  for (const auto& r : refusals) cell.err << r << "\n";
  if (!refusals.empty()) return false;
  const std::string& name = cell.part ? cell.part->cell : cell.config.cell;
  ipc::CellSegment* segment = cell.segment.get();  // outlives the topics (Cell's member order)
  cell.ros = RosBridge::open(cell.config, name, cell.part ? cell.part->controller : std::string(), cell.net,
                             [segment] { segment->layout().engine_doorbell.ring(); }, cell.err);
  if (cell.ros) {
    cell.log.line() << "ROS 2 topics under " << ipc::ros_topic_root(name)
                    << " (DDS domain " << cell.config.ros.domain << ")\n";
  }
  return cell.ros != nullptr;
}

/// The engine (restored from the journal on resume), the device fleet, the router, the journal, the control
/// socket, the ROS 2 topics and a part's gates.
bool start_services(Cell& cell, std::vector<DeviceSlot> slots) {
  const CellConfig& config = cell.config;
  cell.engine = std::make_unique<engine::Engine>(cell.net);
  if (cell.journal.resumed()) cell.journal.restore(*cell.engine, cell.clock);
  cell.statistics = cell.journal.resumed() ? cell.journal.resumed()->statistics : CellStatistics(cycle_of(*cell.net));
  cell.statistics.use_net(*cell.net);
  std::vector<CommandRouter::Device> routed;
  for (const auto& slot : slots)
    routed.push_back({slot.name, &cell.segment->layout().endpoints[slot.endpoint]});
  cell.router = std::make_unique<CommandRouter>(*cell.engine, std::move(routed), cell.log, *cell.trace);
  cell.router->while_waiting([&cell] { cell.beat(); });
  if (cell.journal.resumed()) restore_bookkeeping(cell);
  cell.fleet = std::make_unique<DeviceFleet>(
      *cell.segment, std::move(slots), cell.options.device_program, config.cell,
      std::chrono::milliseconds(static_cast<std::int64_t>(config.limits.heartbeat_s * 1000)),
      cell.journal.resumed().has_value(), cell.log, cell.err, *cell.trace, config.file);
  if (!cell.journal.open(cell.net, *cell.engine, cell.clock)) return false;
  auto server = ipc::ControlServer::start(ipc::control_socket_path(cell.segment->name()), control_access(config));
  if (!server) {
    cell.err << base::format_compiler_style({{config.file}, "control socket: " + server.error().message}) << "\n";
    return false;
  }
  cell.server = std::move(server.value());
  // On the server's thread: the cell log takes lines from any thread.
  cell.server->on_refused(
      [&log = cell.log](const std::string& message) { log.line(LogLevel::WARN) << "control socket: " << message; });
  if (config.ros.topics && !open_ros_topics(cell)) return false;
  if (!cell.part) return true;
  cell.gates = cell.part->connect(*cell.net, cell.err);
  cell.router->use_gates(cell.gates.get());
  return cell.gates != nullptr;
}

}  // namespace

std::vector<std::string> Cell::device_names() const {
  std::vector<std::string> out;
  for (const auto& d : cell_devices()) out.push_back(d.name);
  return out;
}

bool assemble_cell(Cell& cell) {
  std::vector<DeviceSlot> slots;
  return check_net(cell) && make_segment(cell) && load_plugins(cell, slots) &&
         start_services(cell, std::move(slots));
}

std::vector<std::string> unknown_devices(const net::CompiledNet& net, const std::string& cell,
                                         const std::vector<std::string>& devices) {
  std::vector<std::string> out;
  for (const auto& action : net.actions) {
    if (std::find(devices.begin(), devices.end(), action.device) != devices.end()) continue;
    std::string names;
    for (const auto& d : devices) names += (names.empty() ? "" : ", ") + d;
    out.push_back(base::format_compiler_style(base::Diagnostic{
        action.where, "action names device '" + action.device + "', which cell '" + cell +
                          "' does not have (devices: " + (names.empty() ? "none" : names) + ")"}));
  }
  return out;
}

}  // namespace cellnet::runtime::detail
