# Fig. 4(a): pick-and-place by one robot, detailed representation (paper section 2).
# Parts arrive at a feeder (source transition `arrive`, gate `feeder.part_present`) and leave from the
# place position (sink transition `take_away`). Between the first transition (`pick`) and the last
# (`place`) runs the detailed path Approach, Grasp, Carry, Release.
# The text: "if the first transition fires it never fires until the last transition fires". The robot's
# task is a sequential net that closes into a cycle through `robot_waiting` (the robot waits for a part):
# `pick` takes that token and only `place` gives it back, so the cycle holds one token and `pick` cannot fire
# again before `place` has ("if there is a loop with no conflict place in a net, the number of tokens in the
# loop is unchanged"). The analyser proves it: in every reachable marking, with every gate free,
# robot_waiting + approach + grasp + carry + release = 1 (tests/analysis/test_paper_net_properties.cpp).
# Fig. 4(b) adds the dummy place "Robot" that shows the robot operating; Fig. 4(c) folds the path into it.
net: fig04a_pick_and_place
places:
  - {id: part_at_feeder, label: Part at the feeder}
  - {id: robot_waiting, tokens: 1, label: Robot waiting for a part, controller: arm}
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
  - {id: pick, label: "Pick (first transition)", in: [part_at_feeder, robot_waiting], out: [approach], controller: arm}
  - {id: approached, in: [approach], out: [grasp], controller: arm}
  - {id: grasped, in: [grasp], out: [carry], controller: arm}
  - {id: carried, in: [carry], out: [release], controller: arm}
  - {id: place, label: "Place (last transition)", in: [release], out: [part_placed, robot_waiting], controller: arm}
  - {id: take_away, label: The conveyor takes the part, in: [part_placed]}
