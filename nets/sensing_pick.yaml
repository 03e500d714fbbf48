# Sensing functions (paper section 2: "the sensing module tests a logical function of sensor values and sends
# the result as a gate"). Two derived signals are the gates of a pick: `part_ready` is a logical function of two
# device signals, `grip_ok` compares the hand's measured grip force (value 1 of its `slip` sample: slip, force
# in N, opening in mm) with a threshold. A weak grip lets the part go and the arm tries again.
# `cellnet sim nets/sensing_pick.yaml --signals nets/sensing_pick.signals` plays it; nets/README.md "Derived
# signals" describes the grammar.
net: sensing_pick
cycle: lifted
derived:
  part_ready: "vision.parts_present and not hand.slipping"
  grip_ok: "hand.slip[1] > 2.5 and not hand.slipping"
places:
  - {id: arm_idle, tokens: 1, label: Arm waiting for a part, controller: arm}
  - id: grasp
    label: Grasp the part
    controller: arm
    action: {device: hand, command: GRASP}
  - id: lift
    label: Lift it to the place position
    controller: arm
    action: {device: arm, command: MOVES, params: {target: place_position}}
  - id: let_go
    label: Let a weakly held part go
    controller: arm
    action: {device: hand, command: RELEASE}
transitions:
  - {id: pick, in: [arm_idle], out: [grasp], permissive: [part_ready], controller: arm}
  - {id: grasped, label: Held firmly, in: [grasp], out: [lift], permissive: [done:grasp, grip_ok], controller: arm}
  - {id: weak_grip, label: Held too weakly, in: [grasp], out: [let_go], permissive: [done:grasp], inhibitive: [grip_ok], controller: arm}
  - {id: retry, in: [let_go], out: [arm_idle], controller: arm}
  - {id: lifted, in: [lift], out: [arm_idle], controller: arm}
