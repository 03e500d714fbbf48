# Paper Fig. 3 run by the supervisor: the robot loads raw parts from the feeder into the lathe's chuck,
# the lathe machines them. The lathe and the feeder are the machine plugin's simulated machining station
# (digital I/O: chuck, cycle, part_ready); the arm and the hand are scripted stand-ins. The feeder holds
# `world.feeder_parts` raw parts; each machined part ends on the station table, where a camera would see
# it. When the feeder is empty the net is idle again (robot and lathe idle).
#   cellnet run configs/chucking-sim.yaml --until-idle [--set world.feeder_parts=3]
cell: chucking
net: ../nets/fig03_chucking.yaml
devices:
  # The feeder first: its part_ready is the net's first gate, so it should be up before the others.
  - {name: feeder, plugin: machine, params: {model: feeder}}
  - {name: lathe, plugin: machine, params: {model: lathe, sim.chuck_s: 0.5, sim.cycle_s: 8}}
  - {name: arm, plugin: scripted, params: {duration: 2.0}}
  - {name: hand, plugin: scripted, params: {duration: 0.5}}
world: {parts: 0, feeder_parts: 2, time_scale: 8}
