# Fig. 11 (left): a complex net before decomposition (paper section 3). One net drives both robots: the
# arm fetches a part and holds it at the hand-over point (`arm_at_handover`); the shared transition
# `handover` gives it to the idle mobile robot, which carries it away, while the arm returns. `handover`
# touches places of both robots (the arm's and the mobile's, on both sides), so it cannot be run by
# either controller alone. fig11b_decomposed.yaml is the decomposition.
net: fig11a_shared_transition
places:
  - {id: arm_idle, tokens: 1, label: Arm idle, controller: arm}
  - id: arm_fetch
    label: Fetch a part
    controller: arm
    action: {device: arm, command: FETCH}
  - {id: arm_at_handover, label: Arm holds the part at the hand-over point, controller: arm}
  - id: arm_return
    label: Arm returns
    controller: arm
    action: {device: arm, command: RETURN}
  - {id: mobile_idle, tokens: 1, label: Mobile robot idle, controller: mobile}
  - id: mobile_carry
    label: Mobile robot carries the part away
    controller: mobile
    action: {device: mobile, command: CARRY}
transitions:
  - {id: fetch, in: [arm_idle], out: [arm_fetch], permissive: [parts.available], controller: arm}
  - {id: arrive, in: [arm_fetch], out: [arm_at_handover], controller: arm}
  - {id: handover, label: "Shared: the arm hands the part to the mobile robot", in: [arm_at_handover, mobile_idle], out: [arm_return, mobile_carry]}
  - {id: returned, in: [arm_return], out: [arm_idle], controller: arm}
  - {id: delivered, label: Part delivered, in: [mobile_carry], out: [mobile_idle], controller: mobile}
