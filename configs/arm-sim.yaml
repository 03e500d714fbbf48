# The arm robot alone against the simulated world: it grasps every part at the station (simulated vision:
# `part_pose: world`) and loads it onto the tray of a mobile robot that stands at its floor origin (the
# floor frame puts the tray where station.pos taught `mobile_tray`). Ends with the arm at home.
#   cellnet run configs/arm-sim.yaml --until-idle
#   cellnet run configs/arm-sim.yaml --until-idle --set world.slip_part=2     # part 2 slips
cell: arm-sim
net: ../nets/arm_pick_and_load.yaml
devices:
  - {name: arm, plugin: arm, params: {part_pose: world, sim.floor: "150 330 0 0 0 0"}}
autostart: true
world: {parts: 3, time_scale: 5}
