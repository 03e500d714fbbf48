// A split cell's controller: the supervisor of its part, joined to the others through its gates (GateSeam).
#include "split/part.hpp"

#include <unistd.h>

#include <algorithm>
#include <optional>

#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "split/gate_exchange.hpp"
#include "supervisor/supervisor.hpp"

namespace cellnet::runtime::detail {

Outcome run_part(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err) {
  auto split = load_split(config, err);
  if (!split) return Outcome::REFUSED;
  const SplitPlan& plan = split->plan;
  const int found = plan.find(options.part);
  if (found < 0) {
    err << config.file << ": the net has no controller '" << options.part << "'\n";
    return Outcome::USAGE;
  }
  const auto me = static_cast<std::size_t>(found);
  auto shared = ipc::CellSegment::attach(ipc::segment_name(config.cell));
  if (!shared) {
    err << config.file << ": cell '" << config.cell
        << "' (split, made by `cellnet run --split-by controller`): " << shared.error().message << "\n";
    return Outcome::FAULT;
  }
  PartRole role;
  role.controller = options.part;
  role.cell = config.cell;
  role.net = &plan.parts[me].net;
  role.whole = compile(split->net);
  role.cell_devices = config.devices;
  role.variables = &shared.value().layout().variables;
  role.launcher = ::getppid();
  role.connect = [&](const net::CompiledNet& net, std::ostream& out) -> std::unique_ptr<GateSeam> {
    std::vector<std::string> controllers;
    for (const auto& p : plan.parts) controllers.push_back(p.controller);
    auto transport = ipc::ShmGateTransport::open(config.cell, controllers, me);
    if (!transport) {
      out << config.file << ": cell '" << config.cell << "': " << transport.error().message << "\n";
      return nullptr;
    }
    return std::make_unique<GateExchange>(plan, me, net, std::move(transport.value()));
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
  mine.journal.clear();
  mine.devices.clear();
  const auto& hosted = plan.parts[me].devices;
  for (const DeviceConfig& d : config.devices) {
    if (std::find(hosted.begin(), hosted.end(), d.name) != hosted.end()) mine.devices.push_back(d);
  }
  Supervisor supervisor(mine, options, log, err, &role);
  return supervisor.run();
}

}  // namespace cellnet::runtime::detail
