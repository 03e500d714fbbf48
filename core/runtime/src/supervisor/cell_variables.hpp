#pragma once
// Defining a net's shared variables in a cell's table: the supervisor's, and a split cell's launcher's.

#include <functional>
#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/base/diagnostic.hpp"
#include "cellnet/ipc/cell_segment.hpp"

namespace cellnet::runtime::detail {

/// Defines every shared variable of `net` in `table` (one already there keeps its value and holder) and gives each
/// fixed-writer variable to its writer's endpoint. Returns each variable's table cell, or an empty list with
/// `error` (FILE:LINE:COL) when one does not fit.
std::vector<int> define_net_variables(ipc::CellVariables& table, const net::CompiledNet& net,
                                      const std::function<ipc::EndpointId(const std::string&)>& endpoint_of,
                                      std::string& error);

/// Each shared variable of `net` whose fixed writer is none of `devices` (of cell `cell`), at its line.
std::vector<base::Diagnostic> unknown_writers(const net::CompiledNet& net, const std::vector<DeviceConfig>& devices,
                                        const std::string& cell);

}  // namespace cellnet::runtime::detail
