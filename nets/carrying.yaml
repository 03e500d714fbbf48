# The two-robot carrying task: paper section 4 and Fig. 14, with "Movement to station" refined as in
# Fig. 17 (section 4.3, subnets/movement_to_station.yaml).
#
# An arm robot with a camera identifies parts at a machining station, grasps one and loads it onto a
# mobile robot, which carries it to the depository. Reading of the text (its figures are lost):
# - The cell waits for the `start` signal with both robots at home (arm_idle, mobile_idle).
# - "Identification": the arm's vision judges whether parts remain; the gate `vision.parts_present`
#   (sampled when the IDENTIFY command has ended) selects "part" or "no part".
# - Part: the arm grasps it; the arm tells the mobile robot to come (signal place `part_found`), and the
#   mobile robot performs "Movement to station". The text says the mobile moves to the station unless
#   "End of task" is on; we let it wait at `mobile_ready` for the arm's verdict (`part_found` or
#   `end_of_task`), so the choice is never raced and every place stays 1-safe.
# - "Loading" starts when both Grasp and Movement to station are done: a shared transition of the two
#   robots (decomposed into a handshake as in Fig. 10 when the controllers are split). The mobile robot
#   holds its position (`mobile_holding`) while the arm loads.
# - After loading the mobile robot moves to the depository and unloads while the arm identifies the next
#   part, so the two work concurrently.
# - No part: "End of task" (signal place to the mobile robot) and the arm returns home; the mobile robot
#   returns home from wherever it waits; with both home the net waits for the next `start`.
# - "Obstacle avoidance" runs repeatedly, gated by the places of the two movements.
# - A blocked path (the TRACK command fails) is handled inside Movement to station: the robot turns in
#   place and the trajectory controller modifies the subgoal. Time-outs on the action places raise
#   alarms for the operator (the upper controller). An alarm this net has a branch for (the faults below)
#   is processed by the net and stops no device; one it has none for stops every device of the cell,
#   which waits for `cellnet ack` (paper Fig. 19; README "Alarms"; the stop signals as places are shown on
#   their own in fig19_alarm_signalling.yaml, so this net stays live).
# Faults (issue 6): a part that slips from the hand during Grasp makes the arm identify again, and with no
# part left sends the mobile robot home (`loading_cancelled`); a slip during Loading returns the arm to
# Identification and the mobile robot to waiting for its verdict; a radio link lost on the way to the
# depository halts the mobile robot (`mobile_halted`) until the operator acknowledges the alarm and raises
# `resume`. Each failure is an alarm (`failed:PLACE`) that stays raised until acknowledged.
# With its gates free the net is live and deadlock-free and every place is 1-safe: the arm and the mobile
# robot are each one token on a state machine, and part_found + (mobile on its way to the station, at the
# station, or holding) = grasp + loading + reidentify + loading_cancelled, so no output place is ever
# marked when its producer fires.
# The arm's programs and position data (programs/*.prg, *.pos) are in the robot language of
# plugins/robot_language/LANGUAGE.md; configs/carrying-sim.yaml runs this net against the simulated cell.
net: carrying
semantics: ce
arbitration: first
# The cycle time is the time per part: between two successive deliveries (`cellnet stats`, the exit summary).
cycle: part_delivered
places:
  # Arm robot (with its hand and its camera).
  - {id: arm_idle, tokens: 1, label: "Arm at home, waiting for start", controller: arm}
  - id: identification
    label: Identification
    controller: arm
    action: {device: vision, command: IDENTIFY, params: {station: machining}, timeout: 30}
  - id: grasp
    label: Grasp
    controller: arm
    action: {device: arm, command: GRASP, program: programs/grasp_part.prg, positions: programs/station.pos, timeout: 20}
  - id: loading
    label: Loading
    controller: arm
    action: {device: arm, command: LOAD, program: programs/load_part.prg, positions: programs/station.pos, timeout: 20}
  - id: arm_return_home
    label: Arm returns home
    controller: arm
    action: {device: arm, command: HOME, program: programs/arm_home.prg, positions: programs/station.pos, timeout: 20}
  # Signal places from the arm to the mobile robot.
  - {id: part_found, label: "Part grasped: mobile robot, come to the station", controller: arm}
  - {id: end_of_task, label: End of task, controller: arm}
  # Mobile robot.
  - {id: mobile_idle, tokens: 1, label: "Mobile robot at home", controller: mobile}
  - {id: mobile_ready, label: "Mobile robot waiting for the arm's verdict", controller: mobile}
  - {id: to_station, label: Movement to station, controller: mobile, subnet: subnets/movement_to_station.yaml}
  - {id: mobile_at_station, label: "Mobile robot at the station", controller: mobile}
  - {id: mobile_holding, label: "Mobile robot holds its position while loading", controller: mobile}
  - id: to_depository
    label: Movement to depository
    controller: mobile
    action: {device: mobile, command: MOVE_TO, program: programs/route_depository.prg, positions: programs/mobile.pos, timeout: 60}
  - id: unloading
    label: Unloading at the depository
    controller: mobile
    action: {device: mobile, command: UNLOAD, timeout: 20}
  - id: mobile_return_home
    label: Mobile robot returns home
    controller: mobile
    action: {device: mobile, command: MOVE_TO, program: programs/route_home.prg, positions: programs/mobile.pos, timeout: 60}
  # Fault handling (issue 6's scenarios); each failure also stays raised as an alarm until acknowledged.
  - id: reidentify
    label: "The part slipped from the hand: look again"
    controller: arm
    action: {device: vision, command: IDENTIFY, params: {station: machining}, timeout: 30}
  - {id: loading_cancelled, label: "No part to load after a loss: mobile robot, go home", controller: arm}
  - {id: mobile_halted, label: "Radio link lost on the way to the depository: halted, waiting for the operator", controller: mobile}
  # Obstacle avoidance with the mobile robot's infrared range sensors.
  - {id: avoidance_idle, tokens: 1, label: "Obstacle avoidance idle", controller: mobile}
  - id: obstacle_avoidance
    label: Obstacle avoidance
    controller: mobile
    action: {device: mobile, command: AVOID, params: {sensors: infrared}}
variables:
  # The next part's pose found by the camera, for the arm: [x_mm, y_mm, angle_deg, part_id] in the world's
  # table frame; only the vision device writes it.
  - {name: part_pose, doubles: 4, writer: vision}
transitions:
  - id: task_start
    label: "Start command received (shared: both robots leave home)"
    in: [arm_idle, mobile_idle]
    out: [identification, mobile_ready]
    permissive: [start]
    controller: arm
  - {id: part_identified, label: "Part present: get its position and grasp it", in: [identification], out: [grasp, part_found], permissive: [vision.parts_present], controller: arm}
  - {id: no_part_left, label: "No part left: end of task", in: [identification], out: [end_of_task, arm_return_home], inhibitive: [vision.parts_present], controller: arm}
  - {id: arm_home, label: Arm at home, in: [arm_return_home], out: [arm_idle], controller: arm}
  - {id: go_to_station, label: Mobile robot leaves for the station, in: [mobile_ready, part_found], out: [to_station], controller: mobile}
  - {id: arrived_at_station, label: Mobile robot at the station, in: [to_station], out: [mobile_at_station], controller: mobile}
  - id: start_loading
    label: "Start loading (shared: grasp done and mobile robot at the station)"
    in: [grasp, mobile_at_station]
    out: [loading, mobile_holding]
    controller: arm
  - id: end_loading
    label: "Part loaded (shared: arm identifies the next part, mobile robot leaves)"
    in: [loading, mobile_holding]
    out: [identification, to_depository]
    controller: arm
  - {id: arrived_at_depository, label: Mobile robot at the depository, in: [to_depository], out: [unloading], controller: mobile}
  - {id: part_delivered, label: Part delivered, in: [unloading], out: [mobile_ready], controller: mobile}
  - {id: go_home, label: "End of task: mobile robot goes home", in: [mobile_ready, end_of_task], out: [mobile_return_home], controller: mobile}
  - {id: mobile_home, label: Mobile robot at home, in: [mobile_return_home], out: [mobile_idle], controller: mobile}
  # A part that slips while grasped is lost: the arm looks again; with none left the mobile robot is sent home.
  - {id: slipped_in_grasp, label: "Grasp failed: the part slipped", in: [grasp], out: [reidentify], permissive: ["failed:grasp"], controller: arm}
  - {id: part_reidentified, label: "Another part found: grasp it", in: [reidentify], out: [grasp], permissive: [vision.parts_present], controller: arm}
  - {id: none_after_loss, label: "No part left after the loss", in: [reidentify], out: [loading_cancelled, arm_return_home], inhibitive: [vision.parts_present], controller: arm}
  - {id: mobile_released, label: "Nothing to load: mobile robot goes home", in: [mobile_at_station, loading_cancelled], out: [mobile_return_home], controller: mobile}
  # A part that slips while being loaded: the mobile robot waits for the arm's next verdict at the station.
  - {id: slipped_in_loading, label: "Loading failed: the part slipped", in: [loading, mobile_holding], out: [identification, mobile_ready], permissive: ["failed:loading"], controller: arm}
  # Radio link lost on the way to the depository (paper Fig. 19): the robot halts until the operator resumes it.
  - {id: link_lost_to_depository, label: "Movement to depository failed: radio link lost", in: [to_depository], out: [mobile_halted], permissive: ["failed:to_depository"], controller: mobile}
  - {id: mobile_resumed, label: "Operator resumes the mobile robot", in: [mobile_halted], out: [to_depository], permissive: [resume], controller: mobile}
  - {id: avoid_to_station, label: "Avoid obstacles on the way to the station", in: [avoidance_idle], out: [obstacle_avoidance], permissive: ["place:to_station/track_subgoal"], controller: mobile}
  - {id: avoid_to_depository, label: "Avoid obstacles on the way to the depository", in: [avoidance_idle], out: [obstacle_avoidance], permissive: ["place:to_depository"], controller: mobile}
  - {id: avoidance_done, label: Obstacle check done, in: [obstacle_avoidance], out: [avoidance_idle], controller: mobile}
# What this cell promises, checked by `cellnet analyze` and by every reload (nets/README.md "Properties").
properties:
  # The shared workspace at the station: the arm reaches over the mobile robot only while it holds still there.
  - {name: shared_workspace, never: "loading and not mobile_holding"}
  # The mutexes of Fig. 18: the current subgoal and the current location are each used by one side at a time.
  - {name: subgoal_mutex, never: "to_station/write_subgoal and to_station/read_subgoal"}
  - {name: location_mutex, never: "to_station/update_location + to_station/check_location + to_station/map_reading >= 2"}
  # The arm is always in exactly one of its states.
  - {name: arm_in_one_state, always: "arm_idle + identification + grasp + loading + reidentify + arm_return_home == 1"}
  # Every part can be delivered: the mobile robot can always come to unload one.
  - {name: part_can_be_delivered, reachable: "enabled(part_delivered)"}
