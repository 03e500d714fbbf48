# "Movement to station" of the carrying task, decomposed as in Fig. 17 (paper section 4.3).
#
# The trajectory controller plans the route (a sequence of subgoals) and hands the target tracking
# controller one subgoal at a time; the tracking controller drives to it (wheel velocity control runs
# below it) and updates the current location. The current subgoal and the current location are shared
# by the two controllers, each guarded by a mutex place (P = take the token, V = put it back, Fig. 18).
# While the robot tracks a subgoal the trajectory controller reads the location once to update its
# local map, which competes with the tracking controller's location update for the `location` mutex.
# When the trajectory controller has read the location after a subgoal it decides: final goal reached
# (gate `mobile_trajectory.at_goal`, reported by the pose sensing) -> leave by `at_station`; otherwise the next
# subgoal. Obstacle avoidance is gated by `place:track_subgoal` from the parent net.
# Blockage: when the wheel velocity control fails to make progress the TRACK command ends `failed`; the
# tracking controller turns the robot in position to find a way past the obstacle (`find_way_past`), and
# the trajectory controller modifies the subgoal and hands it over again (back to `next_subgoal`).
# `failed:track_subgoal` clears when the place is entered again, so each blockage is handled once.
# The two controllers are two endpoints of the cell: device `mobile_trajectory` (trajectory controller) and device
# `mobile_tracking` (target tracking controller). A P transition hands a variable to the device of the
# action place it marks; only that device may write it until V puts the token back.
# The entry place is the route planning, the exit place `at_station`; the mutex and map-loop tokens stay
# inside, so the macro place remains 1-safe. The final goal is reported only with the local map loop back at
# `map_idle` (the read arc of `goal_reached`), so when `at_station` is marked the block holds nothing else:
# it is a proper refinement (`cellnet analyze` checks it; README "Refinement").
net: movement_to_station
interface: {entry: [plan_route], exit: [at_station]}
places:
  - id: plan_route
    label: Plan route to the station (global path planner)
    controller: trajectory
    action: {device: mobile_trajectory, command: PLAN_ROUTE, program: ../programs/route_station.prg, positions: ../programs/mobile.pos}
  - {id: next_subgoal, label: "Subgoal computed, to be handed over", controller: trajectory}
  - {id: subgoal_free, tokens: 1, mutex: true, label: "Mutex: current subgoal", controller: trajectory}
  - {id: location_free, tokens: 1, mutex: true, label: "Mutex: current location", controller: tracking}
  - id: write_subgoal
    label: Write current subgoal
    controller: trajectory
    action: {device: mobile_trajectory, command: WRITE_SUBGOAL}
  - {id: subgoal_set, label: "New subgoal for the tracking controller", controller: trajectory}
  - id: read_subgoal
    label: Read current subgoal
    controller: tracking
    action: {device: mobile_tracking, command: READ_SUBGOAL}
  - id: track_subgoal
    label: Target tracking to the subgoal
    controller: tracking
    action: {device: mobile_tracking, command: TRACK, params: {control: state_feedback}, timeout: 30}
  - id: update_location
    label: Write current location
    controller: tracking
    action: {device: mobile_tracking, command: WRITE_LOCATION}
  - {id: subgoal_reached, label: "Subgoal reached (to the trajectory controller)", controller: tracking}
  - id: check_location
    label: Read current location, decide
    controller: trajectory
    action: {device: mobile_trajectory, command: READ_LOCATION}
  - id: find_way_past
    label: Turn in position to find a way past the obstacle
    controller: tracking
    action: {device: mobile_tracking, command: TURN_IN_PLACE}
  - {id: at_station, label: "At the station", controller: trajectory}
  - {id: map_idle, tokens: 1, label: Local map up to date, controller: trajectory}
  - id: map_reading
    label: Read location for the local map
    controller: trajectory
    action: {device: mobile_trajectory, command: READ_LOCATION, params: {purpose: map}}
  - {id: map_updated, label: Local map updated for this subgoal, controller: trajectory}
variables:
  - {name: subgoal, doubles: 2, mutex: subgoal_free}    # [x_mm, y_mm] on the floor
  - {name: location, doubles: 3, mutex: location_free}  # [x_mm, y_mm, theta_rad]
transitions:
  - {id: route_planned, in: [plan_route], out: [next_subgoal], controller: trajectory}
  - {id: lock_subgoal_w, label: P(subgoal), in: [next_subgoal, subgoal_free], out: [write_subgoal], controller: trajectory}
  - {id: unlock_subgoal_w, label: V(subgoal), in: [write_subgoal], out: [subgoal_free, subgoal_set], controller: trajectory}
  - {id: lock_subgoal_r, label: P(subgoal), in: [subgoal_set, subgoal_free], out: [read_subgoal], controller: tracking}
  - {id: unlock_subgoal_r, label: "V(subgoal), start tracking", in: [read_subgoal], out: [subgoal_free, track_subgoal], controller: tracking}
  - {id: blocked, label: "Tracking failed: blocked", in: [track_subgoal], out: [find_way_past], permissive: ["failed:track_subgoal"], controller: tracking}
  - {id: way_found, label: Trajectory controller modifies the subgoal, in: [find_way_past], out: [next_subgoal], controller: tracking}
  - {id: lock_location_w, label: P(location), in: [track_subgoal, location_free], out: [update_location], controller: tracking}
  - {id: unlock_location_w, label: V(location), in: [update_location], out: [location_free, subgoal_reached], controller: tracking}
  - {id: lock_location_r, label: P(location), in: [subgoal_reached, location_free], out: [check_location], controller: trajectory}
  - {id: next_subgoal_needed, label: "V(location), goal not yet reached", in: [check_location], out: [location_free, next_subgoal], inhibitive: [mobile_trajectory.at_goal], controller: trajectory}
  - {id: goal_reached, label: "V(location), final goal reached", in: [check_location], read: [map_idle], out: [location_free, at_station], permissive: [mobile_trajectory.at_goal], controller: trajectory}
  - {id: map_lock, label: P(location) for the map, in: [map_idle, location_free], out: [map_reading], permissive: ["place:track_subgoal"], controller: trajectory}
  - {id: map_unlock, label: V(location), in: [map_reading], out: [location_free, map_updated], controller: trajectory}
  - {id: map_rearm, label: Ready for the next subgoal, in: [map_updated], out: [map_idle], inhibitive: ["place:track_subgoal"], controller: trajectory}
