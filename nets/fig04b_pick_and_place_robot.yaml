# Fig. 4(b): the pick-and-place of Fig. 4(a) with the dummy place "Robot" in the direct path from the
# first transition (`pick`) to the last (`place`), parallel to the detailed path (paper section 2).
# A token in `robot` means the robot is "operating". Fig. 4(a) already fires `pick` again only after
# `place` (its cycle through `robot_waiting` holds one token), so the dummy place constrains nothing more:
# it is added to stand for the macro state of the task, which Fig. 4(c) keeps without the detailed path.
# (Parallel paths between two transitions hold at most as many tokens as the shortest of them has places:
# the dummy path has one, so robot = approach + grasp + carry + release in every reachable marking.)
net: fig04b_pick_and_place_robot
places:
  - {id: part_at_feeder, label: Part at the feeder}
  - {id: robot_waiting, tokens: 1, label: Robot waiting for a part, controller: arm}
  - {id: robot, label: "Robot (operating)", controller: arm}
  - id: approach
    label: Approach the part
    controller: arm
    action: {device: arm, command: APPRO, params: {target: part, distance: "50"}}
  - id: grasp
    label: Grasp
    controller: arm
    action: {device: hand, command: GRASP}
  - id: carry
    label: Carry to the place position
    controller: arm
    action: {device: arm, command: MOVES, params: {target: place_position}}
  - id: release
    label: Release
    controller: arm
    action: {device: hand, command: RELEASE}
  - {id: part_placed, label: Part placed}
transitions:
  - {id: arrive, label: A part arrives, out: [part_at_feeder], permissive: [feeder.part_present]}
  - {id: pick, label: "Pick (first transition)", in: [part_at_feeder, robot_waiting], out: [approach, robot], controller: arm}
  - {id: approached, in: [approach], out: [grasp], controller: arm}
  - {id: grasped, in: [grasp], out: [carry], controller: arm}
  - {id: carried, in: [carry], out: [release], controller: arm}
  - {id: place, label: "Place (last transition)", in: [release, robot], out: [part_placed, robot_waiting], controller: arm}
  - {id: take_away, label: The conveyor takes the part, in: [part_placed]}
