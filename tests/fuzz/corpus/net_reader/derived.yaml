net: derived
places:
  - {id: idle, tokens: 1}
  - id: grasp
    action: {device: hand, command: GRASP}
transitions:
  - {id: pick, in: [idle], out: [grasp], permissive: [part_ready]}
  - {id: grasped, in: [grasp], out: [idle], permissive: [grip_ok]}
derived:
  part_ready: "vision.parts_present and not hand.slipping"
  grip_ok: "hand.slip[1] > 2.5 and (done:grasp or -1 < hand.slip[2]) and not part_ready"
  loop: "not loop or later"
  later: "enabled(pick) or place:idle + 0.5 >= 1"
