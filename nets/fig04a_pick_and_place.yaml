# Fig. 4(a): pick-and-place by one robot, detailed representation (paper section 2).
# Parts arrive at a feeder (source transition `arrive`, gate `feeder.part_present`) and leave from the
# place position (sink transition `take_away`). Between the first transition (`pick`) and the last
# (`place`) runs the detailed path Approach, Grasp, Carry, Release.
# The paper asks that once the first transition fires it does not fire again until the last one has
# fired, "because a real robot may load or unload only one part at a time". This detailed net alone
# does not guarantee it: with parts arriving fast, `pick` fires again while the previous part is still
# on the path, so the path holds several parts (the test shows it). Fig. 4(b) adds the dummy place.
net: fig04a_pick_and_place
places:
  - {id: part_at_feeder, label: Part at the feeder}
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
  - {id: pick, label: "Pick (first transition)", in: [part_at_feeder], out: [approach], controller: arm}
  - {id: approached, in: [approach], out: [grasp], controller: arm}
  - {id: grasped, in: [grasp], out: [carry], controller: arm}
  - {id: carried, in: [carry], out: [release], controller: arm}
  - {id: place, label: "Place (last transition)", in: [release], out: [part_placed], controller: arm}
  - {id: take_away, label: The conveyor takes the part, in: [part_placed]}
