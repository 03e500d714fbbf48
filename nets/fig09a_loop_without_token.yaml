# Fig. 9(a): a net with a loop that holds no token (paper section 2): it falls into a deadlock "because
# of inconsistency with respect to transition firing". An inconsistent specification of a hand-over at a
# fixture: robot 1 places its part only once robot 2 has cleared the fixture (`fixture_cleared`), and
# robot 2 clears the fixture only once robot 1 has placed the part (`part_placed`). The loop
#   place_part -> part_placed -> clear_fixture -> fixture_cleared -> place_part
# holds no token and no transition can ever put one in, so after both robots have fetched their parts
# the net is stuck: `place_part` and `clear_fixture` each wait for the other.
net: fig09a_loop_without_token
places:
  - {id: r1_idle, tokens: 1, label: Robot 1 idle, controller: robot1}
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
  - {id: r2_idle, tokens: 1, label: Robot 2 idle, controller: robot2}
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
transitions:
  - {id: r1_start, in: [r1_idle], out: [r1_fetch], controller: robot1}
  - {id: r1_fetched, in: [r1_fetch], out: [r1_ready], controller: robot1}
  - {id: place_part, label: Place the part (needs a cleared fixture), in: [r1_ready, fixture_cleared], out: [r1_placing, part_placed], controller: robot1}
  - {id: r1_done, in: [r1_placing], out: [r1_idle], controller: robot1}
  - {id: r2_start, in: [r2_idle], out: [r2_fetch], controller: robot2}
  - {id: r2_fetched, in: [r2_fetch], out: [r2_ready], controller: robot2}
  - {id: clear_fixture, label: Clear the fixture (needs a placed part), in: [r2_ready, part_placed], out: [r2_clearing, fixture_cleared], controller: robot2}
  - {id: r2_done, in: [r2_clearing], out: [r2_idle], controller: robot2}
