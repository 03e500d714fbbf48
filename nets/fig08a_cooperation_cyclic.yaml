# Fig. 8(a): cooperation between two robots, cyclic representation (paper section 2). Each robot's task
# is a cyclic sequential net; the composite net is their union, synchronized by two shared transitions:
# `join_parts` (both have fetched their part: robot 1 holds the base while robot 2 attaches the cover)
# and `release_assembly` (both finished: robot 1 puts the assembly down, both go back to idle).
# "One holding some part while the other attaches some other part to it" (section 1).
# The gate `parts.available` lets each robot start a cycle.
net: fig08a_cooperation_cyclic
places:
  - {id: r1_idle, tokens: 1, label: Robot 1 idle, controller: robot1}
  - id: r1_fetch
    label: Robot 1 fetches the base
    controller: robot1
    action: {device: arm1, command: FETCH, params: {part: base}}
  - id: r1_hold
    label: Robot 1 holds the base
    controller: robot1
    action: {device: arm1, command: HOLD}
  - id: r1_put_down
    label: Robot 1 puts the assembly down
    controller: robot1
    action: {device: arm1, command: PUT_DOWN}
  - {id: r2_idle, tokens: 1, label: Robot 2 idle, controller: robot2}
  - id: r2_fetch
    label: Robot 2 fetches the cover
    controller: robot2
    action: {device: arm2, command: FETCH, params: {part: cover}}
  - id: r2_attach
    label: Robot 2 attaches the cover
    controller: robot2
    action: {device: arm2, command: ATTACH}
  - id: r2_retract
    label: Robot 2 retracts
    controller: robot2
    action: {device: arm2, command: RETRACT}
transitions:
  - {id: r1_start, in: [r1_idle], out: [r1_fetch], permissive: [parts.available], controller: robot1}
  - {id: r2_start, in: [r2_idle], out: [r2_fetch], permissive: [parts.available], controller: robot2}
  - {id: join_parts, label: "Shared: both parts fetched", in: [r1_fetch, r2_fetch], out: [r1_hold, r2_attach]}
  - {id: release_assembly, label: "Shared: cover attached", in: [r1_hold, r2_attach], out: [r1_put_down, r2_retract]}
  - {id: r1_done, in: [r1_put_down], out: [r1_idle], controller: robot1}
  - {id: r2_done, in: [r2_retract], out: [r2_idle], controller: robot2}
