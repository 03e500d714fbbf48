# The carrying task of carrying-sim.yaml with every device in its own `cellnet device` process, so a crashing
# or killed device does not take the supervisor down (the crash tests use it):
#   cellnet run configs/carrying-sim-process.yaml --until-idle
cell: carrying-process
net: ../nets/carrying.yaml
devices:
  - {name: vision, plugin: vision, mode: process}
  - {name: arm, plugin: arm, mode: process}
  - name: mobile
    plugin: mobile
    mode: process
    params: {role: trajectory, radio.latency_s: 0.02, radio.loss: 0.05}
  - name: mobile_trajectory
    plugin: mobile
    mode: process
    params: {role: trajectory, radio.latency_s: 0.02, radio.loss: 0.05}
  - name: mobile_tracking
    plugin: mobile
    mode: process
    params: {role: tracking, radio.latency_s: 0.02, radio.loss: 0.05}
autostart: true
# Generous for a loaded machine: a device missing its heartbeat this long counts as lost.
limits: {heartbeat_s: 1.0}
world: {parts: 3, seed: 1, time_scale: 10}
