// SPDX-License-Identifier: Apache-2.0
#pragma once
// Which alarms the net processes itself and which stop the whole cell (paper Fig. 19): the one rule a whole cell
// and every controller of a split cell judge an alarm by.

#include <string>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::runtime::detail {

/// What the supervisor does with one raised alarm.
struct AlarmHandling {
  /// true: every active device of the cell is told to stop and the cell holds until `cellnet ack` (exit 3 under
  /// --until-idle); false: the net processes the alarm, and the supervisor stops no device.
  bool stop_cell = false;
  std::string reason;  ///< why, phrased for the log: "transition T handles it", "on_alarm: stop_cell of place P", ...
};

/// Judges alarm signal `alarm` raised for action place `place` against `whole`, the whole cell's net (for a split
/// cell its undecomposed net, so that every controller judges an alarm as the whole cell would). The place's
/// `on_alarm: net | stop_cell` decides when it says; otherwise the net processes the alarm when some transition
/// has it as a permissive gate (a branch for it), and any other alarm stops the cell.
AlarmHandling judge_alarm(const net::CompiledNet& whole, const std::string& alarm, const std::string& place);

}  // namespace cellnet::runtime::detail
