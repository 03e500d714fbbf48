# The arm on its own (paper section 4.2): grasp each part at the machining station and load it onto the
# mobile robot's tray, until a grasp finds no part left; then the arm goes home. A part that slips from
# the hand on the way (the fault scenario) fails the loading; the arm goes on with the next part.
# Run it with the arm's simulation backend: cellnet run configs/arm-sim.yaml --until-idle
net: arm_pick_and_load
semantics: ce
arbitration: first
places:
  - {id: arm_idle, tokens: 1, label: "Arm at home, waiting for start", controller: arm}
  - id: grasp
    label: Grasp
    controller: arm
    action: {device: arm, command: GRASP, program: programs/grasp_part.prg, positions: programs/station.pos, timeout: 30}
  - id: loading
    label: Loading
    controller: arm
    action: {device: arm, command: LOAD, program: programs/load_part.prg, positions: programs/station.pos, timeout: 30}
  - id: arm_return_home
    label: Arm returns home
    controller: arm
    action: {device: arm, command: HOME, program: programs/arm_home.prg, positions: programs/station.pos, timeout: 30}
  - {id: finished, label: "All parts loaded, arm at home", controller: arm}
transitions:
  - {id: task_start, in: [arm_idle], out: [grasp], permissive: [start], controller: arm}
  - {id: part_grasped, in: [grasp], out: [loading], controller: arm}
  - {id: no_part_left, label: "The grasp found no part", in: [grasp], out: [arm_return_home], permissive: ["failed:grasp"], controller: arm}
  - {id: part_loaded, in: [loading], out: [grasp], controller: arm}
  - {id: part_slipped, label: "The part slipped from the hand", in: [loading], out: [grasp], permissive: ["failed:loading"], controller: arm}
  - {id: arm_home, in: [arm_return_home], out: [finished], controller: arm}
