// SPDX-License-Identifier: Apache-2.0
#pragma once
// The split cells the split-run tests share (paper Fig. 10, 11): the carrying cell run whole and split, with the
// checks that the split one does what the whole one does, and the two-controller handover cell.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "cellnet/sim/world.hpp"
#include "run_command.hpp"
#include "unique_cell.hpp"

namespace cellnet::test {

#ifdef CELLNET_SANITIZED
inline const std::string SLOW_BUILD_SETS = " --set world.time_scale=4";  // as the other carrying tests
#else
inline const std::string SLOW_BUILD_SETS;
#endif

/// Per device, the commands `--log-commands` logged, in order, as "COMMAND place".
inline std::map<std::string, std::vector<std::string>> commands_per_device(const std::string& log) {
  std::map<std::string, std::vector<std::string>> out;
  static const std::regex line(R"(command [0-9]+ to ([A-Za-z0-9_-]+): ([A-Za-z0-9_]+) \(place ([^)]+)\))");
  for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it) {
    out[(*it)[1].str()].push_back((*it)[2].str() + " " + (*it)[3].str());
  }
  return out;
}

/// Leaves out the obstacle avoidance passes: they repeat while the robot moves, and how many fit into a move
/// depends on the machine's timing, in a whole cell as much as in a split one.
inline std::map<std::string, std::vector<std::string>> without_avoidance(std::map<std::string, std::vector<std::string>> in) {
  for (auto& [device, list] : in) std::erase_if(list, [](const std::string& c) { return c.starts_with("AVOID "); });
  return in;
}

inline std::size_t delivered(const std::string& cell) {
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  EXPECT_TRUE(world.attached()) << error;
  const std::size_t n = world.attached() ? world.snapshot().delivered : 0;
  sim::remove_world(cell);
  return n;
}

/// Runs the carrying cell whole until idle (a fresh world, cell `cell`) and returns its log; it delivers every part.
inline std::string run_whole_carrying_cell(const std::string& cell) {
  const auto whole = run_cellnet("run " + source_path("configs/carrying-sim.yaml") +
                                     " --until-idle --log-commands --set cell=" + cell + SLOW_BUILD_SETS,
                                 scratch_dir());
  EXPECT_EQ(whole.exit_code, 0) << whole.out << whole.err;
  EXPECT_EQ(delivered(cell), 3U);
  return whole.out;
}

/// Every device of the carrying cell got the same commands in the split run (its controllers' logs, `split_log`)
/// as in the whole one, obstacle avoidance aside (and it ran).
inline void expect_same_commands_per_device(const std::string& whole_log, const std::string& split_log) {
  const auto expected = commands_per_device(whole_log);
  const auto got = commands_per_device(split_log);
  for (const char* device : {"vision", "arm", "mobile", "mobile_trajectory", "mobile_tracking"}) {
    ASSERT_TRUE(expected.count(device)) << device << " got no command in the whole cell";
    ASSERT_TRUE(got.count(device)) << device << " got no command in the split cell";
  }
  EXPECT_EQ(without_avoidance(got), without_avoidance(expected));
  EXPECT_GT(got.at("mobile").size(), without_avoidance(got).at("mobile").size()) << "obstacle avoidance ran";
}

/// Runs the carrying cell whole, then split by controller with `split_args` (` --transport dds`), and checks the
/// split one delivers every part, each controller ends well, and each device got the same commands.
inline void expect_split_carrying_cell_does_what_the_whole_does(const std::string& tag, const std::string& split_args) {
  const std::string whole_log = run_whole_carrying_cell(unique_cell(tag + "-whole"));
  const std::string split_cell = unique_cell(tag + "-split");
  const auto split = run_cellnet("run " + source_path("configs/carrying-sim.yaml") +
                                     " --until-idle --log-commands --split-by controller --set cell=" + split_cell +
                                     split_args + SLOW_BUILD_SETS,
                                 scratch_dir());
  ASSERT_EQ(split.exit_code, 0) << split.out << split.err;
  EXPECT_EQ(delivered(split_cell), 3U);
  EXPECT_NE(split.out.find("split cell '" + split_cell + "' into 4 controllers"), std::string::npos) << split.out;
  EXPECT_NE(split.out.find("trajectory: cell " + split_cell + ".trajectory, devices: mobile_trajectory"),
            std::string::npos)
      << split.out;
  EXPECT_NE(split.out.find("every controller is idle and no gate message is in flight"), std::string::npos) << split.out;
  EXPECT_NE(split.out.find("exit codes: arm 0 mobile 0 trajectory 0 tracking 0"), std::string::npos) << split.out;
  // One supervisor per controller, each with its own summary.
  for (const char* c : {"arm", "mobile", "trajectory", "tracking"}) {
    EXPECT_NE(split.out.find("summary: cell " + split_cell + "." + c + ","), std::string::npos) << c << "\n" << split.out;
  }
  expect_same_commands_per_device(whole_log, split.out);
}

// Two controllers and a shared transition: `left`'s device writes a shared variable and raises a signal that
// `right` reads; `right`'s device checks the value. Each part is a cell of its own for `cellnet status`.
inline std::string write_handover_cell(const std::filesystem::path& dir, const std::string& cell, const std::string& extra) {
  write_file(dir, "net.yaml", R"(net: handover
places:
  - {id: a_idle, tokens: 1, controller: left}
  - {id: a_work, controller: left, action: {device: a, command: WORK}}
  - {id: a_ready, controller: left}
  - {id: a_done, controller: left}
  - {id: b_idle, tokens: 1, controller: right}
  - {id: b_work, controller: right, action: {device: b, command: CHECK}}
  - {id: b_done, controller: right}
transitions:
  - {id: go, in: [a_idle], out: [a_work], permissive: [start], controller: left}
  - {id: worked, in: [a_work], out: [a_ready], controller: left}
  - {id: hand_over, in: [a_ready, b_idle], out: [a_done, b_work], permissive: [a.part_present]}
  - {id: checked, in: [b_work], out: [b_done], permissive: [a.part_present], controller: right}
variables:
  - {name: pose, doubles: 2, writer: a}
)");
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n"
                 "  - {name: a, plugin: scripted, params: {duration: 0.2, write.WORK: \"pose=1.5,2.5\", "
                 "set.part_present: 0.05}}\n"
                 "  - {name: b, plugin: scripted, params: {duration: 0.2, expect.CHECK: \"pose=1.5,2.5\"" + extra + "}}\n"
                 "autostart: true\n");
  return cell;
}

}  // namespace cellnet::test
