# Fig. 11 (right): the net of fig11a_shared_transition.yaml decomposed into two simple nets, one per
# robot, by the procedure of paper section 3:
#   1. a new place `mobile_ready_to_take` (the mobile's) is added in parallel to the input place
#      `arm_at_handover` of the decomposed transition `handover`;
#   2. transitions are added at the input and output of the two places: the input transition of the new
#      place is a source transition (`mobile_offer`), and `handover` is split into the arm's
#      `arm_hand_over` and the mobile's `mobile_take_over`;
#   3. each of the two places sends internal gate signals to the input and output transitions of the
#      other while it holds a token: `place:arm_at_handover` enables the source transition and holds
#      back `mobile_take_over` until the arm has let go; `place:mobile_ready_to_take` enables
#      `arm_hand_over` and holds back the arm's `arrive` (no new part at the hand-over point while a
#      hand-over is pending).
# The source transition also waits until the mobile robot is free (inhibitive place:mobile_carry), as
# `handover` in the complex net waits for `mobile_idle`; so both nets send the same commands at the
# same times (the test checks it). The mobile robot needs no idle place here: the source transition
# makes its token and `delivered` consumes it. Every arc now stays inside one controller; the gate
# arcs are carried by asynchronous messages between the robots.
net: fig11b_decomposed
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
  - {id: mobile_ready_to_take, label: Mobile robot ready to take the part, controller: mobile}
  - id: mobile_carry
    label: Mobile robot carries the part away
    controller: mobile
    action: {device: mobile, command: CARRY}
transitions:
  - {id: fetch, in: [arm_idle], out: [arm_fetch], permissive: [parts.available], controller: arm}
  - {id: arrive, in: [arm_fetch], out: [arm_at_handover], inhibitive: ["place:mobile_ready_to_take"], controller: arm}
  - {id: arm_hand_over, label: "Arm's half of the hand-over", in: [arm_at_handover], out: [arm_return], permissive: ["place:mobile_ready_to_take"], controller: arm}
  - {id: returned, in: [arm_return], out: [arm_idle], controller: arm}
  - {id: mobile_offer, label: "Source transition: the arm is at the hand-over point", out: [mobile_ready_to_take], permissive: ["place:arm_at_handover"], inhibitive: ["place:mobile_carry"], controller: mobile}
  - {id: mobile_take_over, label: "Mobile's half of the hand-over", in: [mobile_ready_to_take], out: [mobile_carry], inhibitive: ["place:arm_at_handover"], controller: mobile}
  - {id: delivered, label: Part delivered, in: [mobile_carry], controller: mobile}
