// SPDX-License-Identifier: Apache-2.0
// `cellnet device`: one device of a running cell in its own process, so a crashing plugin cannot take the
// supervisor down. It asks the cell what to host, then serves through the same rings an in-process device
// uses.
#include "cellnet/runtime/device_main.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <ostream>

#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/plugin_host/plugin_library.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "device/device_host.hpp"

namespace cellnet::runtime {
namespace {

std::atomic<detail::DeviceHost*> g_running_host{nullptr};

}  // namespace

void request_device_stop() noexcept {
  if (auto* host = g_running_host.load()) host->request_stop();
}

Outcome run_device(const DeviceOptions& options, std::ostream& err) {
  const std::string segment_name = ipc::segment_name(options.cell);
  if (segment_name.empty()) {
    err << "cellnet device: '" << options.cell << "' is not a cell name\n";
    return Outcome::USAGE;
  }
  auto answer = ipc::control_request(ipc::control_socket_path(segment_name),
                                     {{"verb", "device_info"}, {"args", {{"name", options.name}}}});
  if (!answer.ok()) {
    err << "cellnet device: "
        << (answer.error().code == ipc::ErrorCode::NO_SUCH_CELL
                ? "no running cell named '" + options.cell + "'"
                : answer.error().message)
        << "\n";
    return answer.error().code == ipc::ErrorCode::NO_SUCH_CELL ? Outcome::NO_CELL : Outcome::FAULT;
  }
  const auto& reply = answer.value();
  if (!reply.value("ok", false)) {
    err << "cellnet device: " << reply["error"].value("message", "refused") << "\n";
    return Outcome::REFUSED;
  }
  const auto& info = reply["result"];
  std::string plugin_path = info["plugin"];
  if (!options.plugin.empty() && options.plugin != plugin_path) {
    auto resolved =
        plugin::resolve_plugin(options.plugin, ".", info["plugin_dirs"].get<std::vector<std::string>>());
    if (!resolved.error.empty()) {
      err << "cellnet device: " << resolved.error << "\n";
      return Outcome::REFUSED;
    }
    plugin_path = resolved.path;
  }
  auto library = plugin::open_plugin(plugin_path);
  if (!library.library) {
    err << "cellnet device: " << library.error << "\n";
    return Outcome::REFUSED;
  }
  auto segment = ipc::CellSegment::attach(segment_name);
  if (!segment) {
    err << "cellnet device: " << segment.error().message << "\n";
    return Outcome::FAULT;
  }
  const detail::CellClock clock(info["clock_origin_ns"].get<std::int64_t>(),
                                info["time_scale"].get<double>());
  detail::DeviceHost host(
      options.name, std::move(library.library), info["params"].get<std::map<std::string, std::string>>(),
      segment.value(), info["endpoint"].get<ipc::EndpointId>(), clock, info["step_period_s"].get<double>());
  // A device of a split cell's part reads and writes the whole cell's variables (DeviceHost::use_variables).
  std::optional<ipc::CellSegment> shared;
  if (info.contains("variables_cell")) {
    auto attached = ipc::CellSegment::attach(ipc::segment_name(info["variables_cell"].get<std::string>()));
    if (!attached) {
      err << "cellnet device: the split cell's variables: " << attached.error().message << "\n";
      return Outcome::FAULT;
    }
    shared.emplace(std::move(attached.value()));
    host.use_variables(shared->layout().variables, info["variable_holder"].get<ipc::EndpointId>());
  }
  if (auto error = host.configure(); !error.empty()) {
    err << error << "\n";
    return Outcome::REFUSED;
  }
  host.follow_supervisor(std::chrono::milliseconds(
      static_cast<std::int64_t>(std::max(0.001, info.value("heartbeat_s", Limits{}.heartbeat_s)) * 1000)));
  g_running_host.store(&host);
  host.run();
  g_running_host.store(nullptr);
  if (!host.failure().empty()) {
    err << host.failure() << "\n";
    return Outcome::FAULT;
  }
  return Outcome::OK;
}

}  // namespace cellnet::runtime
