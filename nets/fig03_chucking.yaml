# Fig. 3: real-time control of a chucking operation with a robot and an external device (a lathe),
# paper section 2. Each action place is a subtask; C1-C6 are the command start requests sent when a
# token enters a place, S1-S6 the acknowledgements or end statuses that the next transition waits for
# (the implicit gate done:PLACE). "Loading" is the macro place of the operation (subnets/
# chuck_loading.yaml: Grasp, Insert, Chuck, Release, Return = C1..C5); after it the lathe machines the
# part (C6 / S6), and the robot and the lathe are free again for the next part.
# The gate `feeder.part_ready` says a raw part waits at the feeder.
net: fig03_chucking
places:
  - {id: robot_idle, tokens: 1, label: Robot idle, controller: robot}
  - {id: machine_idle, tokens: 1, label: Lathe idle with open chuck, controller: machine}
  - {id: loading, label: Loading, controller: robot, subnet: subnets/chuck_loading.yaml}
  - id: machining
    label: "Machining (C6 / S6)"
    controller: machine
    action: {device: lathe, command: RUN, params: {program: O1001, code: C6}, timeout: 120}
transitions:
  - id: begin_loading
    label: A raw part waits, robot and lathe idle
    in: [robot_idle, machine_idle]
    out: [loading]
    permissive: [feeder.part_ready]
    controller: robot
  - {id: end_loading, label: Part chucked and robot clear, in: [loading], out: [robot_idle, machining], controller: robot}
  - {id: end_machining, label: Part machined, in: [machining], out: [machine_idle], controller: machine}
