// SPDX-License-Identifier: Apache-2.0
#pragma once
// A cell's shared variables (paper Fig. 18): defined in a cell's table (the supervisor's, a split cell's
// launcher's), handed over by firings, checked before a reload.

#include <functional>
#include <memory>
#include <ostream>
#include <span>
#include <string>
#include <utility>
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

/// The shared variables a supervisor's devices use and the handovers its net's firings make.
/// @note The engine thread only.
class CellVariables {
 public:
  /// Variables in `table`, their writers named among `cell_devices` (every device of the cell, split or not),
  /// declared by `declared` (a split cell's whole net) or, when null, by the net that runs.
  CellVariables(ipc::CellVariables& table, std::vector<DeviceConfig> cell_devices,
                std::shared_ptr<const net::CompiledNet> declared)
      : table_(table), cell_devices_(std::move(cell_devices)), declared_(std::move(declared)) {}

  /// Defines the variables of the net (one already there, of a resumed segment or the old net on a reload, keeps
  /// its value and holder; one the old net had and this one lacks loses its holder) and works out whom each
  /// transition of `running` hands which variable to. False with
  /// `error` (FILE:LINE:COL) when one does not fit the table.
  bool define(const net::CompiledNet& running, std::string& error);
  /// A split cell's reload: the variables are declared by `declared`, its new whole net, from the next define().
  void declare(std::shared_ptr<const net::CompiledNet> declared) { declared_ = std::move(declared); }
  /// P and V of paper Fig. 18: a firing that takes a mutex place's token hands its variables to the device of the
  /// action place it marks; one that puts the token back clears the holder.
  void hand_over(net::TransitionId t) noexcept;
  /// The handovers a firing of `t` makes: (table cell, the endpoint it goes to; ipc::no_endpoint: released).
  [[nodiscard]] std::span<const std::pair<int, ipc::EndpointId>> handovers(net::TransitionId t) const {
    return handovers_[t];
  }
  /// Resume: a taken-over segment's holders were cleared; each mutex-guarded variable goes back to the device of
  /// the marked action place a handover gave it to (the device of a restored command may write it again).
  void restore_holders(std::span<const std::uint32_t> marking);
  /// Why the reloaded net `next` cannot have its variables served by the running cell's (none: it can).
  [[nodiscard]] std::vector<std::string> refusals(const net::CompiledNet& next, const std::vector<DeviceConfig>& devices,
                                                  const std::string& cell) const;
  /// The id the variables know device `name` by: its index among the cell's devices (no two parts share one).
  [[nodiscard]] ipc::EndpointId holder_id(const std::string& name) const;
  /// One `summary: shared variable X: N writes refused` line per variable that refused writes.
  void print_summary(std::ostream& out) const;
  /// The table the devices read and write.
  [[nodiscard]] ipc::CellVariables& table() { return table_; }

 private:
  ipc::CellVariables& table_;
  std::vector<DeviceConfig> cell_devices_;
  std::shared_ptr<const net::CompiledNet> declared_;
  const net::CompiledNet* running_ = nullptr;
  std::vector<int> cells_;  ///< per variable of the declaring net: its cell in the table
  /// Per transition of the running net: (variable cell, endpoint it goes to; no_endpoint: released).
  std::vector<std::vector<std::pair<int, ipc::EndpointId>>> handovers_;
};

}  // namespace cellnet::runtime::detail
