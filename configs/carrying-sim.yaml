# The two-robot carrying task (paper section 4) in simulation, the README's main job:
#   cellnet run configs/carrying-sim.yaml --until-idle [--set world.parts=5]
# The mobile robot is the real `mobile` plugin twice: its trajectory controller (`mobile`) and its target
# tracking controller (`mobile_tracking`), which share the current subgoal and location through the net's
# shared variables. The camera and the arm are scripted stand-ins until their plugins land: the stand-in
# camera reports whether parts remain at the station, the stand-in arm moves a part from the station into
# its hand (GRASP) and onto the mobile robot's tray (LOAD), all in the shared simulated world.
cell: carrying
net: ../nets/carrying.yaml
devices:
  - name: vision
    plugin: scripted
    params: {duration.IDENTIFY: 0.8, present.parts_present: AT_STATION}
  - name: arm
    plugin: scripted
    params: {duration.GRASP: 3.0, duration.LOAD: 2.5, duration.HOME: 2.0, move.GRASP: "AT_STATION>IN_HAND",
             move.LOAD: "IN_HAND>ON_MOBILE"}
  - name: mobile
    plugin: mobile
    params: {role: trajectory, radio.latency_s: 0.02, radio.loss: 0.05}
  - name: mobile_tracking
    plugin: mobile
    params: {role: tracking, radio.latency_s: 0.02, radio.loss: 0.05}
autostart: true
# Generous for a loaded machine: a device missing its heartbeat this long counts as lost.
limits: {heartbeat_s: 1.0}
world: {parts: 3, seed: 1, time_scale: 10}
