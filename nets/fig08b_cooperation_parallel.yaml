# Fig. 8(b): the same cooperation as Fig. 8(a) in parallel representation (paper section 2): one start
# transition forks into the two robots' paths, the shared transitions synchronize them, and one end
# transition joins them back into a single idle place of the cell. Equivalent to Fig. 8(a) in the sense
# its header states (the same reachable markings and steps projected on the six action places), which
# tests/analysis/test_paper_net_properties.cpp proves with the analyser.
# Runs against scripted robots: cellnet run configs/fig08b-scripted.yaml --until-idle
net: fig08b_cooperation_parallel
cycle: release_assembly
places:
  - {id: cell_idle, tokens: 1, label: Both robots idle}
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
  - {id: r1_done, label: Robot 1 finished, controller: robot1}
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
  - {id: r2_done, label: Robot 2 finished, controller: robot2}
transitions:
  - {id: start, label: "Fork: both robots start", in: [cell_idle], out: [r1_fetch, r2_fetch], permissive: [arm1.parts_available]}
  - {id: join_parts, label: "Shared: both parts fetched", in: [r1_fetch, r2_fetch], out: [r1_hold, r2_attach]}
  - {id: release_assembly, label: "Shared: cover attached", in: [r1_hold, r2_attach], out: [r1_put_down, r2_retract]}
  - {id: r1_finished, in: [r1_put_down], out: [r1_done], controller: robot1}
  - {id: r2_finished, in: [r2_retract], out: [r2_done], controller: robot2}
  - {id: end, label: "Join: both robots idle", in: [r1_done, r2_done], out: [cell_idle]}
