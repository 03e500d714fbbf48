// SPDX-License-Identifier: Apache-2.0
// A split cell's controller: the supervisor of its part, joined to the others through its gates (GateSeam).
#include "split/part.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <optional>
#include <sstream>
#include <thread>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/dds_settings.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "dds_loader.hpp"
#include "split/gate_exchange.hpp"
#include "split/lone_part.hpp"
#include "split/split_segment.hpp"
#include "split/variable_handover.hpp"
#include "supervisor/supervisor.hpp"

namespace cellnet::runtime::detail {
namespace {

/// Tries this often to find or make the shared segment of a cell whose parts start one by one.
constexpr int SEGMENT_TRIES = 50;

/// The segment of the whole cell: the launcher's; or, for a part started on its own (`--part` over DDS, one
/// machine's hosts as network namespaces), the one the first part made, which this one makes if none did.
std::optional<ipc::CellSegment> attach_or_make_segment(const CellConfig& config, const net::Net& whole,
                                                       bool resume, std::ostream& err) {
  std::string last;
  for (int i = 0; i < SEGMENT_TRIES; ++i) {
    auto attached = ipc::CellSegment::attach(ipc::segment_name(config.cell));
    if (attached) return std::move(attached.value());
    last = attached.error().message;
    if (config.split.transport != GateTransportKind::DDS) break;  // over shm only the launcher makes it
    std::ostringstream why;
    ipc::ErrorCode code = ipc::ErrorCode::SYSTEM;
    // A resumed part takes over the segment its maker left when killed (maybe itself), values kept.
    auto made = make_split_segment(config, *compile(whole), resume, why, &code);
    if (made) return made;
    // Another part made it between our attach and our create: attach to it on the next try.
    if (code != ipc::ErrorCode::ALREADY_RUNNING && code != ipc::ErrorCode::STALE) {
      err << why.str();
      return std::nullopt;
    }
    last = why.str();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  err << base::format_compiler_style(
             {{config.file}, "cell '" + config.cell + "' (split, made by `cellnet run --split-by controller`): " + last})
      << "\n";
  return std::nullopt;
}

/// The DDS domain, configuration and lease the cell file's `split` section names.
ipc::DdsSettings dds_settings(const CellConfig& config) {
  ipc::DdsSettings settings;
  settings.domain = config.split.dds_domain;
  settings.config_file = config.split.dds_config;
  settings.lease = std::chrono::milliseconds(static_cast<std::int64_t>(config.split.lease_s * 1000));
  return settings;
}

/// The gate transport the cell file names (`split.transport`), joined as controller `me`.
ipc::Result<std::unique_ptr<ipc::GateTransport>> open_transport(const CellConfig& config,
                                                               const std::vector<std::string>& controllers,
                                                               std::size_t me) {
  if (config.split.transport == GateTransportKind::DDS) {
    auto dds = dds_library("`split.transport: dds`");
    if (!dds) return dds.error();
    return dds.value()->open_gate_transport(config.cell, controllers, me, dds_settings(config));
  }
  auto shm = ipc::ShmGateTransport::open(config.cell, controllers, me);
  if (!shm) return shm.error();
  return std::unique_ptr<ipc::GateTransport>(std::move(shm).value());
}

/// True when the split launcher started this process (SPLIT_LAUNCHER_ENV names its parent).
bool started_by_launcher() {
  const char* launcher = std::getenv(SPLIT_LAUNCHER_ENV);
  return launcher != nullptr && std::to_string(::getppid()) == launcher;
}

}  // namespace

Outcome run_part(const CellConfig& file_config, const RunOptions& options, std::ostream& log, std::ostream& err) {
  CellConfig config = file_config;  // a resume after a reload runs the reloaded net
  auto split = load_split_to_resume(config, options.part, options.resume, log, err);
  if (!split) return Outcome::REFUSED;
  const SplitPlan& plan = split->plan;
  const int found = plan.find(options.part);
  if (found < 0) {
    err << base::format_compiler_style({{config.file}, "the net has no controller '" + options.part + "'"}) << "\n";
    return Outcome::USAGE;
  }
  const auto me = static_cast<std::size_t>(found);
  auto shared = attach_or_make_segment(config, split->net, options.resume, err);
  if (!shared) return Outcome::FAULT;
  PartRole role;
  role.controller = options.part;
  role.cell = config.cell;
  role.net = &plan.parts[me].net;
  role.whole = compile(split->net);
  role.cell_devices = config.devices;
  role.variables = &shared->layout().variables;
  role.launcher = ::getppid();
  role.connect = [&](const net::CompiledNet& net, std::ostream& out) -> std::unique_ptr<GateSeam> {
    std::vector<std::string> controllers;
    for (const auto& p : plan.parts) controllers.push_back(p.controller);
    auto transport = open_transport(config, controllers, me);
    if (!transport) {
      out << base::format_compiler_style({{config.file}, "cell '" + config.cell + "': " + transport.error().message})
          << "\n";
      return nullptr;
    }
    // Made also for a cell without a variable under a mutex place: a reload may bring one.
    auto handover = std::make_unique<VariableHandover>(me, plan.parts.size(), *role.variables,
                                                       guarded_variables(split->net, plan, *role.variables));
    return std::make_unique<GateExchange>(plan, me, net, std::move(transport).value(), std::move(handover));
  };
  role.stop_cell = [&config, controller = options.part](const std::string& alarm) {
    // The launcher answers at once and passes it on from its own loop, so no controller waits on another.
    const auto answer =
        ipc::control_request(ipc::control_socket_path(ipc::segment_name(config.cell)),
                             {{"verb", "stop_cell"}, {"args", {{"alarm", alarm}, {"controller", controller}}}});
    (void)answer;  // a launcher that is gone cannot pass it on; this controller stopped its own devices already
  };
  CellConfig mine = config;
  mine.cell = part_cell_name(config.cell, options.part);
  mine.journal = part_journal_path(config.journal, options.part);  // each part journals its own net part
  // Without a launcher to carry a reload, a part over DDS carries it itself (and takes the others' phases).
  std::unique_ptr<LonePart> alone;
  if (config.split.transport == GateTransportKind::DDS && !started_by_launcher()) {
    alone = std::make_unique<LonePart>(config, *split, me, mine.journal, log);
    if (auto opened = alone->open(dds_settings(config)); !opened) {
      err << base::format_compiler_style({{config.file}, "cell '" + config.cell + "': " + opened.error().message})
          << "\n";
      return Outcome::FAULT;
    }
    role.reload_alone = [&alone](const nlohmann::json& args, const LonePart::AskSelf& self) {
      return alone->coordinate(args, self);
    };
    role.stop_cell = [&alone](const std::string& alarm) { alone->pass_on_stop(alarm); };
  }
  mine.devices.clear();
  const auto& hosted = plan.parts[me].devices;
  for (const DeviceConfig& d : config.devices) {
    if (std::find(hosted.begin(), hosted.end(), d.name) != hosted.end()) mine.devices.push_back(d);
  }
  Supervisor supervisor(mine, options, log, err, &role);
  return supervisor.run();
}

}  // namespace cellnet::runtime::detail
