net: cycle_seed
cycle: back
places:
  - {id: idle, tokens: 1}
  - {id: work, action: {device: arm, command: GO}}
transitions:
  - {id: go, in: [idle], out: [work]}
  - {id: back, in: [work], out: [idle]}
