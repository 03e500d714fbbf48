# Fig. 19: signalling between controllers (paper section 4.3): alarm, stop and end signals are places.
# Three controllers of the mobile robot: the trajectory controller (upper), the target tracking
# controller and the wheel velocity controller (the active controller to be stopped).
# - `start`: the trajectory controller starts a mission; it sends "go" signals (places) to the others.
# - Time-out: `track` carries `timeout: 5`; when the tracking command has not ended in time the engine
#   raises the alarm `timeout:track`. The tracking controller's alarm branch (`track_timed_out`, gated
#   by that alarm) sends the alarm signal `alarm_to_trajectory` to the upper controller. The trajectory
#   controller processes the alarm (`handle_alarm`) and then sends `stop_to_wheels`, which stops the
#   active wheel controller.
# - End: when the final goal is reached the tracking controller sends `end_to_trajectory`; the
#   trajectory controller then sends the end signal `end_to_wheels` to the rest of the system.
# Either way the wheels are stopped and all three controllers are back at idle. A raised alarm stays
# raised until it is acknowledged, and a new mission cannot start before (inhibitive timeout:track).
net: fig19_alarm_signalling
places:
  - {id: traj_idle, tokens: 1, label: Trajectory controller idle, controller: trajectory}
  - {id: traj_supervising, label: Mission running, controller: trajectory}
  - id: handle_alarm
    label: Process the alarm
    controller: trajectory
    action: {device: mobile, command: HANDLE_ALARM, params: {log: "true"}}
  - {id: go_to_tracking, label: "Signal: start tracking", controller: trajectory}
  - {id: go_to_wheels, label: "Signal: start the wheels", controller: trajectory}
  - {id: stop_to_wheels, label: "Signal: stop", controller: trajectory}
  - {id: end_to_wheels, label: "Signal: end", controller: trajectory}
  - {id: track_idle, tokens: 1, label: Tracking controller idle, controller: tracking}
  - id: track
    label: Target tracking to the final goal
    controller: tracking
    action: {device: mobile, command: TRACK, timeout: 5}
  - {id: alarm_to_trajectory, label: "Signal: alarm", controller: tracking}
  - {id: end_to_trajectory, label: "Signal: end (final goal reached)", controller: tracking}
  - {id: wheels_idle, tokens: 1, label: Wheel controller idle, controller: wheels}
  - id: wheels_enable
    label: Enable the wheel velocity loops
    controller: wheels
    action: {device: wheels, command: ENABLE}
  - {id: wheels_active, label: Wheel velocity control active, controller: wheels}
  - id: wheels_stopping
    label: Stop the wheels
    controller: wheels
    action: {device: wheels, command: STOP}
transitions:
  - {id: mission_start, in: [traj_idle], out: [traj_supervising, go_to_tracking, go_to_wheels], permissive: [start], inhibitive: ["timeout:track"], controller: trajectory}
  - {id: trajectory_alarm, label: Alarm received, in: [traj_supervising, alarm_to_trajectory], out: [handle_alarm], controller: trajectory}
  - {id: send_stop, label: "Alarm processed: stop the active controllers", in: [handle_alarm], out: [traj_idle, stop_to_wheels], controller: trajectory}
  - {id: trajectory_end, label: End received, in: [traj_supervising, end_to_trajectory], out: [traj_idle, end_to_wheels], controller: trajectory}
  - {id: track_start, in: [track_idle, go_to_tracking], out: [track], controller: tracking}
  - {id: goal_reached, label: Final goal reached, in: [track], out: [track_idle, end_to_trajectory], controller: tracking}
  - {id: track_timed_out, label: Time-out, in: [track], out: [track_idle, alarm_to_trajectory], permissive: ["timeout:track"], controller: tracking}
  - {id: wheels_start, in: [wheels_idle, go_to_wheels], out: [wheels_enable], controller: wheels}
  - {id: wheels_enabled, in: [wheels_enable], out: [wheels_active], controller: wheels}
  - {id: wheels_stop, label: Stop signal, in: [wheels_active, stop_to_wheels], out: [wheels_stopping], controller: wheels}
  - {id: wheels_end, label: End signal, in: [wheels_active, end_to_wheels], out: [wheels_stopping], controller: wheels}
  - {id: wheels_stopped, in: [wheels_stopping], out: [wheels_idle], controller: wheels}
