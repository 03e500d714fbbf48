// SPDX-License-Identifier: Apache-2.0
// Shared variables of a net, defined in a cell's table (paper Fig. 18).
#include "supervisor/cell_variables.hpp"

#include <algorithm>

#include "cellnet/base/compiler_style.hpp"

namespace cellnet::runtime::detail {

std::vector<int> define_net_variables(ipc::CellVariables& table, const net::CompiledNet& net,
                                      const std::function<ipc::EndpointId(const std::string&)>& endpoint_of,
                                      std::string& error) {
  std::vector<int> cells;
  for (const auto& v : net.variables) {
    const auto mutex = v.mutex_place < 0 ? ipc::no_endpoint : static_cast<std::uint32_t>(v.mutex_place);
    const int cell = table.find_or_define(v.name, mutex, v.doubles * sizeof(double));
    if (cell < 0 || table.size(cell) != v.doubles * sizeof(double)) {
      error = base::format_compiler_style(base::Diagnostic{v.where, "shared variable '" + v.name + "': the cell's table (" +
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

bool CellVariables::define(const net::CompiledNet& running, std::string& error) {
  running_ = &running;
  const net::CompiledNet& declared = declared_ ? *declared_ : running;
  std::vector<int> before = std::move(cells_);
  cells_ = define_net_variables(table_, declared, [this](const std::string& d) { return holder_id(d); }, error);
  if (!error.empty()) return false;
  // A reload that drops a variable: no device may write it any more (its cell stays, others may map it).
  for (const int cell : before) {
    if (std::find(cells_.begin(), cells_.end(), cell) == cells_.end()) table_.clear_holder(cell);
  }
  // A part fires the whole net's transitions under their own ids: local ones, and the commit of a shared one.
  handovers_.assign(running.transition_count(), {});
  for (net::TransitionId t = 0; t < running.transition_count(); ++t) {
    const std::int64_t source = declared_ ? declared.find_transition(running.transition_ids[t]) : t;
    if (source < 0) continue;
    for (const auto& h : declared.handovers[static_cast<std::size_t>(source)]) {
      const ipc::EndpointId to =
          h.action < 0 ? ipc::no_endpoint : holder_id(declared.actions[static_cast<std::size_t>(h.action)].device);
      handovers_[t].emplace_back(cells_[h.variable], to);
    }
  }
  return true;
}

void CellVariables::hand_over(net::TransitionId t) noexcept {
  for (const auto& [cell, to] : handovers_[t]) table_.set_holder(cell, to);
}

void CellVariables::restore_holders(std::span<const std::uint32_t> marking) {
  const net::CompiledNet& declared = declared_ ? *declared_ : *running_;
  for (const auto& handovers : declared.handovers) {
    for (const auto& h : handovers) {
      if (h.action < 0) continue;
      const auto action = static_cast<std::size_t>(h.action);
      for (net::PlaceId p = 0; p < declared.place_count() && p < marking.size(); ++p) {
        if (declared.place_action[p] == h.action && marking[p] > 0) {
          table_.set_holder(cells_[h.variable], holder_id(declared.actions[action].device));
        }
      }
    }
  }
}

ipc::EndpointId CellVariables::holder_id(const std::string& name) const {
  const auto index = find_device(cell_devices_, name);
  return index ? static_cast<ipc::EndpointId>(*index) : ipc::no_endpoint;  // writers were checked at load
}

std::vector<std::string> CellVariables::refusals(const net::CompiledNet& next, const std::vector<DeviceConfig>& devices,
                                                 const std::string& cell) const {
  std::vector<std::string> out;
  std::size_t fresh = 0;
  for (const auto& d : unknown_writers(next, devices, cell)) out.push_back(d.message);
  for (const auto& v : next.variables) {
    const int at = table_.find(v.name);
    if (at < 0) {
      ++fresh;
    } else if (table_.size(at) != v.doubles * sizeof(double)) {
      out.push_back("shared variable '" + v.name + "' holds " + std::to_string(table_.size(at) / sizeof(double)) +
                    " numbers in the running cell and " + std::to_string(v.doubles) + " in the new net");
    }
  }
  if (table_.defined_count() + fresh > ipc::CellVariables::capacity) {
    out.push_back("the new net's " + std::to_string(fresh) + " new shared variables do not fit the cell's table (" +
                  std::to_string(ipc::CellVariables::capacity - table_.defined_count()) + " free)");
  }
  return out;
}

void CellVariables::print_summary(std::ostream& out) const {
  const net::CompiledNet& declared = declared_ ? *declared_ : *running_;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const auto refused = table_.refused_writes(cells_[i]);
    if (refused > 0) out << "summary: shared variable " << declared.variables[i].name << ": " << refused << " writes refused\n";
  }
}

}  // namespace cellnet::runtime::detail
