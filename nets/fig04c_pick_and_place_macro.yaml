# Fig. 4(c): macro representation of the pick-and-place (paper section 2). The place `robot` represents
# the macro state of the task ("the robot is operating") without the detailed net; loading the net
# replaces it by subnets/pick_and_place.yaml, which gives back Fig. 4(b).
net: fig04c_pick_and_place_macro
places:
  - {id: part_at_feeder, label: Part at the feeder}
  - {id: robot_waiting, tokens: 1, label: Robot waiting for a part, controller: arm}
  - {id: robot, label: "Robot: pick and place (macro)", controller: arm, subnet: subnets/pick_and_place.yaml}
  - {id: part_placed, label: Part placed}
transitions:
  - {id: arrive, label: A part arrives, out: [part_at_feeder], permissive: [feeder.part_present]}
  - {id: pick, label: "Pick (first transition)", in: [part_at_feeder, robot_waiting], out: [robot], controller: arm}
  - {id: place, label: "Place (last transition)", in: [robot], out: [part_placed, robot_waiting], controller: arm}
  - {id: take_away, label: The conveyor takes the part, in: [part_placed]}
