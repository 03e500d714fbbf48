# Fig. 2(a): the macro representation of a robotic action (paper section 2). The place `move_home`
# stands for the whole action; loading the net replaces it by subnets/robotic_action.yaml (Fig. 2(b)),
# so the expanded net runs Start, Action, End, Completed exactly like fig02b_robotic_action.yaml.
net: fig02a_robotic_action_macro
places:
  - {id: ready, tokens: 1, label: Robot ready}
  - {id: move_home, label: Move home (macro), controller: arm, subnet: subnets/robotic_action.yaml}
  - {id: finished, label: Finished}
transitions:
  - {id: request, label: Request the action, in: [ready], out: [move_home], permissive: [start]}
  - {id: release, label: Action completed, in: [move_home], out: [finished]}
