// SPDX-License-Identifier: Apache-2.0
// The handled/unhandled rule of alarms: the place's on_alarm, else whether a transition has a branch for it.
#include "supervisor/alarm_handling.hpp"

namespace cellnet::runtime::detail {

AlarmHandling judge_alarm(const net::CompiledNet& whole, const std::string& alarm, const std::string& place) {
  if (const auto p = whole.find_place(place); p >= 0) {
    const auto action = whole.place_action[static_cast<std::size_t>(p)];
    const net::OnAlarm on_alarm =
        action < 0 ? net::OnAlarm::DEFAULT : whole.actions[static_cast<std::size_t>(action)].on_alarm;
    if (on_alarm == net::OnAlarm::NET) return {false, "the net processes it (on_alarm: net of place " + place + ")"};
    if (on_alarm == net::OnAlarm::STOP_CELL) return {true, "on_alarm: stop_cell of place " + place};
  }
  if (const auto s = whole.find_signal(alarm); s >= 0) {
    const auto signal = static_cast<net::SignalId>(s);
    for (net::TransitionId t = 0; t < whole.transition_count(); ++t) {
      for (const auto& g : whole.permissive[t]) {
        if (g.kind != net::GateKind::PLACE && g.index == signal) {
          return {false, "the net processes it (transition " + whole.transition_ids[t] + ")"};
        }
      }
    }
  }
  return {true, "no transition of the net handles it"};
}

}  // namespace cellnet::runtime::detail
