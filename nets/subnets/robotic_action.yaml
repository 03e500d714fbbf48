# Fig. 2(b): the detailed representation of one robotic action, used as the subnet of the macro place of
# Fig. 2(a) (fig02a_robotic_action_macro.yaml). Paper section 2: "A robotic action is modeled by two
# transitions and one condition": at the "Start" transition the command is sent to the robot, the token
# in "Action" means the action is in progress, at the "End" transition the end status is received
# (the implicit gate done:action), and "Completed" holds afterwards.
# The entry place `requested` receives the macro place's token; `completed` is where it leaves.
net: robotic_action
interface: {entry: [requested], exit: [completed]}
places:
  - {id: requested, label: Action requested}
  - id: action
    label: Action (in progress)
    action: {device: arm, command: MOVE, program: ../programs/arm_home.prg, positions: ../programs/station.pos, timeout: 10}
  - {id: completed, label: Completed}
transitions:
  - {id: start, label: "Start: command sent", in: [requested], out: [action]}
  - {id: end, label: "End: status received", in: [action], out: [completed]}
