# Fig. 7: a net model with task selection and its robot-language program (paper section 2, VAL [18]).
# The robot picks a part and inspects it; the decision place `inspect` has two output transitions in
# conflict, settled by the gate condition from the sensing module: `vision.part_ok` permissive on one,
# inhibitive on the other, so exactly one is enabled once the inspection has ended. The same task in
# VAL II, written with direct commands for the robot controller (the lowest-level representation of
# the subtasks), is programs/fig07_sort.val:
#    1 APPRO PART, 50 / 2 MOVES PART / 3 GRASP 20 / 4 DEPART 50 / 5 IF SIG(1001) THEN 10
#    6 APPRO REJECT, 50 / 7 MOVES REJECT / 8 OPENI / 9 GOTO 13
#   10 APPRO GOOD, 50 / 11 MOVES GOOD / 12 OPENI / 13 DEPART 50
# Places pick, inspect, place_good and place_reject correspond to lines 1-4, 5, 10-13 and 6-9.
net: fig07_task_selection_val
places:
  - {id: idle, tokens: 1, label: Robot idle, controller: robot}
  - id: pick
    label: Pick the part (lines 1-4)
    controller: robot
    action: {device: arm, command: PICK, program: programs/grasp_part.prg, positions: programs/station.pos}
  - id: inspect
    label: Inspect (line 5, IF SIG(1001))
    controller: robot
    action: {device: vision, command: INSPECT}
  - id: place_good
    label: Place in the good bin (lines 10-13)
    controller: robot
    action: {device: arm, command: PLACE, params: {bin: good}}
  - id: place_reject
    label: Place in the reject bin (lines 6-9)
    controller: robot
    action: {device: arm, command: PLACE, params: {bin: reject}}
transitions:
  - {id: start_pick, label: A part waits, in: [idle], out: [pick], permissive: [feeder.part_present], controller: robot}
  - {id: picked, in: [pick], out: [inspect], controller: robot}
  - {id: part_good, label: SIG(1001) on, in: [inspect], out: [place_good], permissive: [vision.part_ok], controller: robot}
  - {id: part_bad, label: SIG(1001) off, in: [inspect], out: [place_reject], inhibitive: [vision.part_ok], controller: robot}
  - {id: good_placed, in: [place_good], out: [idle], controller: robot}
  - {id: reject_placed, in: [place_reject], out: [idle], controller: robot}
