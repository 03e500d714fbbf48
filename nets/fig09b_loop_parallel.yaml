# Fig. 9(b): the net of Fig. 9(a) in parallel representation (paper section 2): one start transition
# forks into the two robots' paths and one end transition joins them. Drawn this way the two paths
# between `start` and `end` cross each other in opposite directions (place_part needs what clear_fixture
# produces and the other way round), which shows the deadlock: after the fetches no transition is
# enabled, with tokens stuck in r1_ready and r2_ready.
net: fig09b_loop_parallel
places:
  - {id: cell_idle, tokens: 1, label: Both robots idle}
  - id: r1_fetch
    label: Robot 1 fetches the part
    controller: robot1
    action: {device: arm1, command: FETCH}
  - {id: r1_ready, label: Robot 1 ready to place, controller: robot1}
  - id: r1_placing
    label: Robot 1 places the part
    controller: robot1
    action: {device: arm1, command: PLACE}
  - {id: part_placed, label: Part placed in the fixture}
  - id: r2_fetch
    label: Robot 2 fetches its clamp tool
    controller: robot2
    action: {device: arm2, command: FETCH}
  - {id: r2_ready, label: Robot 2 ready to clear, controller: robot2}
  - id: r2_clearing
    label: Robot 2 clears the fixture
    controller: robot2
    action: {device: arm2, command: CLEAR}
  - {id: fixture_cleared, label: Fixture cleared}
  - {id: r1_done, label: Robot 1 finished, controller: robot1}
  - {id: r2_done, label: Robot 2 finished, controller: robot2}
transitions:
  - {id: start, in: [cell_idle], out: [r1_fetch, r2_fetch]}
  - {id: r1_fetched, in: [r1_fetch], out: [r1_ready], controller: robot1}
  - {id: place_part, label: Place the part (needs a cleared fixture), in: [r1_ready, fixture_cleared], out: [r1_placing, part_placed], controller: robot1}
  - {id: r1_placed, in: [r1_placing], out: [r1_done], controller: robot1}
  - {id: r2_fetched, in: [r2_fetch], out: [r2_ready], controller: robot2}
  - {id: clear_fixture, label: Clear the fixture (needs a placed part), in: [r2_ready, part_placed], out: [r2_clearing, fixture_cleared], controller: robot2}
  - {id: r2_cleared, in: [r2_clearing], out: [r2_done], controller: robot2}
  - {id: end, in: [r1_done, r2_done], out: [cell_idle]}
