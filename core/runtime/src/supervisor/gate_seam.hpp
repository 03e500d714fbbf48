// SPDX-License-Identifier: Apache-2.0
#pragma once
// How a supervisor that runs one controller's part of a split cell reaches the other controllers: the one
// interface the split part implements, so the supervisor never depends on the split (only the other way round).

#include <sys/types.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/ipc/layout.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/net.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/split_plan.hpp"

namespace cellnet::runtime::detail {

/// This controller's end of the gate messages between the controllers of a split cell.
/// @note The engine thread only.
class GateSeam {
 public:
  virtual ~GateSeam() = default;
  /// Applies every waiting update from the other controllers to `engine`; returns how many.
  virtual std::size_t apply(engine::Engine& engine) = 0;
  /// Sends the owned gates whose value changed (all of them the first time).
  virtual void publish(const engine::Engine& engine) = 0;
  /// Sends a hosted device's signal `name` (`DEVICE.NAME`) to the controllers that read it; false when none does.
  virtual bool forward_device_signal(const std::string& name, bool value) = 0;
  /// Shared variable `cell` (of the cell's table) was released by a firing here: its value goes to the
  /// controllers that may take its mutex next, ahead of the gates that let them.
  virtual void release_variable(int cell) = 0;
  /// True when an update waits to be applied.
  [[nodiscard]] virtual bool pending() const = 0;
  /// True when updates wait to be sent (the transport was full).
  [[nodiscard]] virtual bool backlogged() const = 0;
  /// Gate messages sent and received so far.
  [[nodiscard]] virtual std::uint64_t sent() const = 0;
  [[nodiscard]] virtual std::uint64_t received() const = 0;
  /// The other controllers found lost since the last call (GateTransport::take_lost).
  virtual std::vector<std::string> take_lost() = 0;
  /// The other controllers back since the last call after they were lost (GateTransport::take_rejoined): the
  /// next publish() sends them every gate they read again.
  virtual std::vector<std::string> take_rejoined() = 0;
  /// This controller's name.
  [[nodiscard]] virtual const std::string& label() const = 0;
  /// A split cell's reload (split_reload): while held, nothing new is sent (what waits in the transport still
  /// goes out), so the gate messages between the controllers come to rest; on release every owned gate and
  /// forwarded device signal is sent again, numbered as the plan bound last.
  virtual void hold_sends(bool held) = 0;
  /// Binds the gates anew to controller `me` of `plan`, running `net` (the reloaded part) of `whole` (the new
  /// net), and hands over the shared variables of `whole` under mutex places, each to its mutex place's owner
  /// in `plan`. Only while sends are held and no update is in flight: an update numbers its gate by the plan
  /// it was sent under.
  virtual void rebind(const SplitPlan& plan, std::size_t me, const net::CompiledNet& net, const net::Net& whole) = 0;
};

/// What running one controller's part of a split cell changes for its supervisor.
struct PartRole {
  std::string controller;
  std::string cell;  ///< the whole cell's name (the world's, the shared variables' segment)
  const net::Net* net = nullptr;  ///< this controller's part of the net
  std::shared_ptr<const net::CompiledNet> whole;  ///< the undecomposed net: shared variables and their handovers
  /// Every device of the whole cell, in its order: a device's index here is its id for the shared variables.
  std::vector<DeviceConfig> cell_devices;
  ipc::CellVariables* variables = nullptr;  ///< the cell's shared variables (in the launcher's segment)
  pid_t launcher = 0;                       ///< the split launcher, this process's parent
  /// Tells the launcher that this controller raised unhandled alarm `alarm`: it has every other controller stop
  /// its devices and hold until the alarm is acknowledged (paper Fig. 19: every active controller stops).
  std::function<void(const std::string& alarm)> stop_cell;
  /// Set for a part started on its own over DDS (no launcher): `cellnet reload CELL.CONTROLLER NET` reloads the
  /// whole split cell from here (LonePart::coordinate), asking this part's own phases of `self`.
  std::function<nlohmann::json(const nlohmann::json& args,
                               const std::function<nlohmann::json(const nlohmann::json& request)>& self)>
      reload_alone;
  /// Connects the gates once the part's net is compiled; nullptr (with the reason written to `err`) on failure.
  std::function<std::unique_ptr<GateSeam>(const net::CompiledNet& net, std::ostream& err)> connect;
};

}  // namespace cellnet::runtime::detail
