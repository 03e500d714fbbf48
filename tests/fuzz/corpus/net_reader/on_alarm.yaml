net: on_alarm
arbitration: external
places:
  - {id: idle, tokens: 1}
  - id: grasp
    action: {device: arm, command: GRASP, timeout: 4}
    on_alarm: stop_cell
  - id: move
    action: {device: mobile, command: MOVE, timeout: 2, alarm: too_slow}
    on_alarm: net
  - {id: done, on_alarm: halt}
  - {id: other, on_alarm: [net]}
transitions:
  - {id: go, in: [idle], out: [grasp, move]}
  - {id: slipped, in: [grasp], out: [done], permissive: ["failed:grasp"]}
  - {id: pick_a, in: [move], out: [other]}
  - {id: pick_b, in: [move], out: [done]}
