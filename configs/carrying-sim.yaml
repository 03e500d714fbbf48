# The two-robot carrying task (paper section 4) in simulation, the README's main job:
#   cellnet run configs/carrying-sim.yaml --until-idle [--set world.parts=5]
# Every device is its real plugin with its simulation backend, all acting on one simulated world:
# - `vision`: a simulated camera renders the station's parts; the OpenCV detector finds them, raises
#   `vision.parts_present` and writes the next part's pose into the shared variable `part_pose`;
# - `arm`: the Cartesian arm with its hand runs programs/grasp_part.prg, load_part.prg and arm_home.prg,
#   taking the part where vision saw it and putting it on the mobile robot's tray;
# - `mobile`: the mobile robot's endpoint for its own controller: the moves to the depository and home, the
#   unloading and the obstacle avoidance passes;
# - `mobile_trajectory` and `mobile_tracking`: its trajectory and target tracking controllers (Movement to
#   station), which share the current subgoal and location through the net's mutex places (paper Fig. 17, 18).
# Each controller of the net has its endpoints of its own, so the cell also runs split by controller:
#   cellnet run configs/carrying-sim.yaml --until-idle --split-by controller
# Faults to try: --set world.slip_part=2 (the second part slips from the hand), and the mobile plugin's
# fault.* parameters (plugins/README.md).
cell: carrying
net: ../nets/carrying.yaml
devices:
  - {name: vision, plugin: vision}
  - {name: arm, plugin: arm}
  - name: mobile
    plugin: mobile
    params: {role: trajectory, radio.latency_s: 0.02, radio.loss: 0.05}
  - name: mobile_trajectory
    plugin: mobile
    params: {role: trajectory, radio.latency_s: 0.02, radio.loss: 0.05}
  - name: mobile_tracking
    plugin: mobile
    params: {role: tracking, radio.latency_s: 0.02, radio.loss: 0.05}
autostart: true
# Generous for a loaded machine: a device missing its heartbeat this long counts as lost.
limits: {heartbeat_s: 1.0}
world: {parts: 3, seed: 1, time_scale: 10}
