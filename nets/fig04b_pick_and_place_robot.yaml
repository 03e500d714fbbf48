# Fig. 4(b): the pick-and-place of Fig. 4(a) with the dummy place "Robot" in the direct path from the
# first transition (`pick`) to the last (`place`), parallel to the detailed path (paper section 2).
# A token in `robot` means the robot is operating. Because `pick` must put a token into `robot` and a
# condition holds at most one, `pick` cannot fire again until `place` has emptied it: the robot loads
# or unloads one part at a time. (Parallel paths between two transitions hold at most as many tokens as
# the shortest of them has places: the dummy path has one.)
net: fig04b_pick_and_place_robot
places:
  - {id: part_at_feeder, label: Part at the feeder}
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
  - {id: pick, label: "Pick (first transition)", in: [part_at_feeder], out: [approach, robot], controller: arm}
  - {id: approached, in: [approach], out: [grasp], controller: arm}
  - {id: grasped, in: [grasp], out: [carry], controller: arm}
  - {id: carried, in: [carry], out: [release], controller: arm}
  - {id: place, label: "Place (last transition)", in: [release, robot], out: [part_placed], controller: arm}
  - {id: take_away, label: The conveyor takes the part, in: [part_placed]}
