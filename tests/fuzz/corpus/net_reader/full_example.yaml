net: pick_and_place
semantics: ce
arbitration: {policy: round-robin, seed: 7}
places:
  - {id: ready, tokens: 1}
  - {id: robot, tokens: 2, capacity: 2}
  - id: grasp
    label: Grasp part
    controller: arm
    action: {device: hand, command: GRASP, program: g.prg, positions: s.pos, params: {force: 12}, timeout: 5.0, alarm: alarm.grasp}
  - {id: m, mutex: true, tokens: 1}
  - {id: done, position: [120, 40]}
transitions:
  - {id: start, in: [ready, robot], out: [grasp], read: [m], permissive: [start, "place:done"], inhibitive: [estop], priority: 1, controller: arm}
  - {id: end, in: [grasp], out: [done, robot]}
  - {id: fail, in: [grasp], out: [ready, robot], permissive: ["timeout:grasp"]}
