# Fig. 2(b): the detailed representation of a robotic action, and the two kinds of "Waiting" place of
# paper section 2.
# - Start transition (sends the command), Action place (in progress), End transition (waits for the end
#   status: the implicit gate done:action), Completed place.
# - "Waiting" for a specified time: an action place served by the `timer` device; after the interval the
#   timer sends the end signal, which is the gate of the place's output transition.
# - "Waiting" for a specified signal: a place without a command; the sensing module tests its logical
#   function and sends the result as the gate (`sensor.part_present`) in place of an end signal.
net: fig02b_robotic_action
places:
  - {id: ready, tokens: 1, label: Robot ready}
  - id: action
    label: Action (in progress)
    controller: arm
    action: {device: arm, command: MOVE, program: programs/arm_home.prg, positions: programs/station.pos, timeout: 10}
  - {id: completed, label: Completed, controller: arm}
  - id: waiting_time
    label: Waiting 1.5 s
    controller: arm
    action: {device: timer, command: wait, params: {interval: 1.5}}
  - {id: waiting_signal, label: Waiting for a part at the sensor, controller: arm}
  - {id: finished, label: Finished, controller: arm}
transitions:
  - {id: start, label: "Start: command sent", in: [ready], out: [action], permissive: [start], controller: arm}
  - {id: end, label: "End: status received", in: [action], out: [completed], controller: arm}
  - {id: begin_wait, label: Start the timer, in: [completed], out: [waiting_time], controller: arm}
  - {id: interval_elapsed, label: Timer end signal, in: [waiting_time], out: [waiting_signal], controller: arm}
  - {id: part_sensed, label: Sensing module reports a part, in: [waiting_signal], out: [finished], permissive: [sensor.part_present], controller: arm}
