// Shared variables of a net, defined in a cell's table (paper Fig. 18).
#include "supervisor/cell_variables.hpp"

namespace cellnet::runtime::detail {

std::vector<int> define_net_variables(ipc::CellVariables& table, const net::CompiledNet& net,
                                      const std::function<ipc::EndpointId(const std::string&)>& endpoint_of,
                                      std::string& error) {
  std::vector<int> cells;
  for (const auto& v : net.variables) {
    const auto mutex = v.mutex_place < 0 ? ipc::no_endpoint : static_cast<std::uint32_t>(v.mutex_place);
    int cell = table.find(v.name);
    if (cell < 0) cell = table.define(v.name, mutex, v.doubles * sizeof(double));
    if (cell < 0 || table.size(cell) != v.doubles * sizeof(double)) {
      error = base::format(base::Diagnostic{v.where, "shared variable '" + v.name + "': the cell's table (" +
                                             std::to_string(ipc::CellVariables::capacity) + " variables) cannot hold it"});
      return {};
    }
    cells.push_back(cell);
    if (v.mutex_place < 0) table.set_holder(cell, endpoint_of(v.writer));
  }
  return cells;
}

std::vector<base::Diagnostic> unknown_writers(const net::CompiledNet& net, const std::vector<DeviceConfig>& devices,
                                        const std::string& cell) {
  std::vector<base::Diagnostic> out;
  for (const auto& v : net.variables) {
    if (v.mutex_place >= 0 || find_device(devices, v.writer)) continue;
    out.push_back({v.where, "shared variable '" + v.name + "' names writer device '" + v.writer + "', which cell '" +
                                cell + "' does not have"});
  }
  return out;
}

}  // namespace cellnet::runtime::detail
