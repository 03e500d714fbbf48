# Fig. 5: a robotic system composed of two motion units (paper section 2): "the number of tokens in the
# dummy place indicates the maximum number of processing or parts processed by each motion unit. The
# overall action is decomposed into detailed actions of constituent motion units by the coordinator."
# Three parts wait at the feeder (`parts_waiting`, capacity 3). The coordinator decomposes the
# overall action on each part into the detailed actions of the two units, each its own device:
# unit 1 (the arm's positioning axes) reaches for the part and transfers it, then unit 2 (the wrist with its
# screwdriver) inserts and fastens it. Each unit has its own dummy place in the direct path from its first
# transition to its last, parallel to its detailed path: `unit1_free` and `unit2_free`, one token each, so
# each unit works on at most one part at a time while the two work on different parts at once (unit 1 takes
# the next part while unit 2 fastens the last). Without its dummy place a unit's two-place path could hold
# two parts, sending the unit a second command while it runs the first. The analyser proves the bound: in
# every reachable marking, with every gate free, unit1_free + unit1_reach + unit1_transfer = 1 and the same
# for unit 2 (tests/analysis/test_paper_net_properties.cpp). A dummy place of k tokens would let k parts in.
# Runs against scripted units: cellnet run configs/fig05-scripted.yaml --until-idle
net: fig05_two_motion_units
cycle: assembled
places:
  - {id: parts_waiting, tokens: 3, capacity: 3, label: Parts at the feeder, controller: coordinator}
  - {id: unit1_free, tokens: 1, label: "Motion unit 1 (dummy place: parts it may process)", controller: unit1}
  - id: unit1_reach
    label: Unit 1 reaches for the part
    controller: unit1
    action: {device: unit1, command: REACH}
  - id: unit1_transfer
    label: Unit 1 transfers it to the fixture
    controller: unit1
    action: {device: unit1, command: TRANSFER}
  - {id: in_fixture, label: Part in the fixture, controller: coordinator}
  - {id: unit2_free, tokens: 1, label: "Motion unit 2 (dummy place: parts it may process)", controller: unit2}
  - id: unit2_insert
    label: Unit 2 inserts the screw
    controller: unit2
    action: {device: unit2, command: INSERT}
  - id: unit2_fasten
    label: Unit 2 fastens it
    controller: unit2
    action: {device: unit2, command: FASTEN}
  - {id: part_done, label: Part assembled, controller: coordinator}
transitions:
  - {id: unit1_start, label: "Coordinator decomposes the action on the next part: unit 1's first transition", in: [parts_waiting, unit1_free], out: [unit1_reach], controller: coordinator}
  - {id: unit1_reached, in: [unit1_reach], out: [unit1_transfer], controller: unit1}
  - {id: unit1_end, label: "Unit 1's last transition", in: [unit1_transfer], out: [in_fixture, unit1_free], controller: unit1}
  - {id: unit2_start, label: "Unit 2's first transition", in: [in_fixture, unit2_free], out: [unit2_insert], controller: unit2}
  - {id: unit2_inserted, in: [unit2_insert], out: [unit2_fasten], controller: unit2}
  - {id: unit2_end, label: "Unit 2's last transition", in: [unit2_fasten], out: [part_done, unit2_free], controller: unit2}
  - {id: assembled, label: The assembled part leaves, in: [part_done], controller: coordinator}
