# Fig. 5: a robotic system composed of two motion units (paper section 2). The coordinator decomposes
# the overall action (prepare an assembly: fetch a screw, fetch a washer, position the housing) into
# three detailed actions, any of which either motion unit can execute. The resource place `units_free`
# (capacity 2, two tokens) is the dummy place of the text: its tokens are the motion units, so at most
# two detailed actions run at once and the third waits for a unit to come free. The overall action ends
# when all three are done (the join `assembly_ready`).
net: fig05_two_motion_units
places:
  - {id: request, tokens: 1, label: Assembly requested}
  - {id: units_free, tokens: 2, capacity: 2, label: Free motion units, controller: coordinator}
  - {id: screw_waiting, label: Fetch screw (waiting for a unit)}
  - {id: washer_waiting, label: Fetch washer (waiting for a unit)}
  - {id: housing_waiting, label: Position housing (waiting for a unit)}
  - id: fetch_screw
    label: Fetch screw
    action: {device: motion_units, command: FETCH, params: {item: screw}}
  - id: fetch_washer
    label: Fetch washer
    action: {device: motion_units, command: FETCH, params: {item: washer}}
  - id: position_housing
    label: Position housing
    action: {device: motion_units, command: POSITION, params: {item: housing}}
  - {id: screw_done, label: Screw fetched}
  - {id: washer_done, label: Washer fetched}
  - {id: housing_done, label: Housing positioned}
  - {id: ready, label: Ready for assembly}
transitions:
  - {id: decompose, label: Coordinator decomposes the action, in: [request], out: [screw_waiting, washer_waiting, housing_waiting], controller: coordinator}
  - {id: assign_screw, label: Take a motion unit, in: [screw_waiting, units_free], out: [fetch_screw], controller: coordinator}
  - {id: assign_washer, label: Take a motion unit, in: [washer_waiting, units_free], out: [fetch_washer], controller: coordinator}
  - {id: assign_housing, label: Take a motion unit, in: [housing_waiting, units_free], out: [position_housing], controller: coordinator}
  - {id: free_screw, label: Give the unit back, in: [fetch_screw], out: [units_free, screw_done], controller: coordinator}
  - {id: free_washer, label: Give the unit back, in: [fetch_washer], out: [units_free, washer_done], controller: coordinator}
  - {id: free_housing, label: Give the unit back, in: [position_housing], out: [units_free, housing_done], controller: coordinator}
  - {id: assembly_ready, label: All detailed actions done, in: [screw_done, washer_done, housing_done], out: [ready], controller: coordinator}
