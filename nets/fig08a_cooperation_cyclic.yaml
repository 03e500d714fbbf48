# Fig. 8(a): cooperation between two robots, cyclic representation (paper section 2). Each robot's task
# is a cyclic sequential net (idle, fetch, hold or attach, put down or retract, idle again); the composite
# net is their union, synchronized by three shared transitions: `start` (both robots idle and parts there:
# each fetches its part), `join_parts` (both have fetched: robot 1 holds the base while robot 2 attaches the
# cover, "one holding some part while the other attaches some other part to it", section 1) and
# `release_assembly` (the cover is attached: robot 1 puts the assembly down, robot 2 retracts).
# The paper calls (a) and (b) "two equivalent net representations". The exact sense, which
# tests/analysis/test_paper_net_properties.cpp proves with the analyser (every gate free): the two nets'
# reachable markings projected on the six action places (what the robots do) are the same set, and so are
# the steps between those projections, so under the same gates each robot is sent the same commands in the
# same order in both. They differ only in the places that say "idle": here one per robot, in (b) the
# cell's `cell_idle` and the robots' `r1_done`, `r2_done`.
# `arm1.parts_available` is robot 1's sensor seeing parts in the tray.
# Runs against scripted robots: cellnet run configs/fig08a-scripted.yaml --until-idle
net: fig08a_cooperation_cyclic
cycle: release_assembly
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
  - {id: start, label: "Shared: both robots idle, parts there", in: [r1_idle, r2_idle], out: [r1_fetch, r2_fetch], permissive: [arm1.parts_available]}
  - {id: join_parts, label: "Shared: both parts fetched", in: [r1_fetch, r2_fetch], out: [r1_hold, r2_attach]}
  - {id: release_assembly, label: "Shared: cover attached", in: [r1_hold, r2_attach], out: [r1_put_down, r2_retract]}
  - {id: r1_done, in: [r1_put_down], out: [r1_idle], controller: robot1}
  - {id: r2_done, in: [r2_retract], out: [r2_idle], controller: robot2}
