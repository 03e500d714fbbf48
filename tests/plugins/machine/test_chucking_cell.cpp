// SPDX-License-Identifier: Apache-2.0
// The machine plugin loaded by `cellnet run`: the chucking net of Fig. 3 runs to completion against the
// simulated lathe and feeder, and a lathe command whose input never comes fails.
#include <gtest/gtest.h>

#include "cellnet/sim/world.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"
#include "unique_cell.hpp"

namespace cellnet::test {
namespace {

sim::WorldState world_after(const std::string& cell) {
  std::string error;
  sim::World world = sim::World::attach({{"cell", cell}}, error);
  EXPECT_TRUE(world.attached()) << error;
  sim::WorldState state = world.attached() ? world.snapshot() : sim::WorldState{};
  sim::remove_world(cell);
  return state;
}

TEST(ChuckingCell, Fig03RunsEveryFeederPartThroughTheLatheToCompletion) {
  const std::string cell = unique_cell("chuck");
  const auto r = run_cellnet("run " + source_path("configs/chucking-sim.yaml") + " --until-idle --set cell=" + cell +
                                 " --set world.feeder_parts=3",
                             scratch_dir());
  const sim::WorldState world = world_after(cell);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // Per part: begin_loading, the five steps of the Loading path, end_loading, end_machining.
  EXPECT_NE(r.out.find("24 firings, commands: arm 9, hand 3, lathe 6, alarms: 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: robot_idle machine_idle"), std::string::npos) << r.out;
  EXPECT_EQ(world.feeder_parts, 0U);
  EXPECT_EQ(world.machined, 3U);
  ASSERT_EQ(world.part_count, 3U);
  for (std::uint32_t i = 0; i < world.part_count; ++i) EXPECT_EQ(world.parts[i].state, sim::PartState::AT_STATION);
}

constexpr const char* RUN_ONLY_NET = R"(net: run_without_chuck
places:
  - {id: ready, tokens: 1}
  - id: machining
    action: {device: lathe, command: RUN, timeout: 60}
  - machined
  - fault
transitions:
  - {id: go, in: [ready], out: [machining], permissive: [start]}
  - {id: end, in: [machining], out: [machined]}
  - {id: stuck, in: [machining], out: [fault], permissive: ["failed:machining"]}
)";

TEST(ChuckingCell, ALatheCycleStartedWithAnOpenChuckFailsAfterTheWaitLimit) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell("chuck-open");
  write_file(dir, "net.yaml", RUN_ONLY_NET);
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: lathe, plugin: machine, params: {wait_limit_s: 1}}\nautostart: true\n"
                 "world: {parts: 0, feeder_parts: 1, time_scale: 4}\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  const sim::WorldState world = world_after(cell);
  EXPECT_NE(r.out.find("final marking: fault"), std::string::npos) << r.out << r.err;
  EXPECT_EQ(world.feeder_parts, 1U);  // the part was never chucked
  EXPECT_EQ(world.machined, 0U);
}

TEST(ChuckingCell, AMalformedCommandSequenceIsRefusedAtStart) {
  const auto dir = scratch_dir();
  write_file(dir, "net.yaml", RUN_ONLY_NET);
  write_file(dir, "cell.yaml",
             "cell: " + unique_cell("chuck-bad") + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: lathe, plugin: machine, params: {command.CLAMP: 'wait no_such_input'}}\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  sim::remove_world(unique_cell("chuck-bad"));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("parameter 'command.CLAMP': the lathe has no input 'no_such_input'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cellnet::test
