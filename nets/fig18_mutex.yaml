# Fig. 18: mutual exclusive access to a shared variable (paper section 4.3). The trajectory controller
# writes the current subgoal and the target tracking controller reads it; both run their own cycles
# concurrently. The mutex place `subgoal_free` is the semaphore: a controller's P transition takes its
# token before the access (critical section), its V transition puts it back after, so the two critical
# places `write_subgoal` and `read_subgoal` are never marked together.
# The gate `mobile.running` keeps both controllers cycling; round-robin arbitration lets neither starve
# when both want the variable at once.
net: fig18_mutex
arbitration: round-robin
places:
  - {id: subgoal_free, tokens: 1, mutex: true, label: "Mutex: current subgoal"}
  - {id: traj_idle, tokens: 1, label: Trajectory controller ready, controller: trajectory}
  - id: traj_plan
    label: Compute the next subgoal
    controller: trajectory
    action: {device: mobile, command: PLAN_SUBGOAL}
  - {id: traj_wants, label: Wants to write the subgoal, controller: trajectory}
  - id: write_subgoal
    label: "Critical section: write the subgoal"
    controller: trajectory
    action: {device: mobile, command: WRITE_SUBGOAL}
  - {id: track_idle, tokens: 1, label: Tracking controller ready, controller: tracking}
  - {id: track_wants, label: Wants to read the subgoal, controller: tracking}
  - id: read_subgoal
    label: "Critical section: read the subgoal"
    controller: tracking
    action: {device: mobile, command: READ_SUBGOAL}
  - id: track_drive
    label: Track the subgoal
    controller: tracking
    action: {device: mobile, command: TRACK}
transitions:
  - {id: traj_start, in: [traj_idle], out: [traj_plan], permissive: [mobile.running], controller: trajectory}
  - {id: traj_planned, in: [traj_plan], out: [traj_wants], controller: trajectory}
  - {id: traj_p, label: P(subgoal), in: [traj_wants, subgoal_free], out: [write_subgoal], controller: trajectory}
  - {id: traj_v, label: V(subgoal), in: [write_subgoal], out: [subgoal_free, traj_idle], controller: trajectory}
  - {id: track_start, in: [track_idle], out: [track_wants], permissive: [mobile.running], controller: tracking}
  - {id: track_p, label: P(subgoal), in: [track_wants, subgoal_free], out: [read_subgoal], controller: tracking}
  - {id: track_v, label: V(subgoal), in: [read_subgoal], out: [subgoal_free, track_drive], controller: tracking}
  - {id: track_driven, in: [track_drive], out: [track_idle], controller: tracking}
