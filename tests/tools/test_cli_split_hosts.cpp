// SPDX-License-Identifier: Apache-2.0
// The carrying cell split into its four controllers on four hosts (issue 15): network namespaces of this
// machine on one bridge, one `cellnet run --part CONTROLLER --transport dds` in each, Cyclone DDS configured for
// the hosts' own interface and unicast peers. Skipped, with the reason, where namespaces cannot be made.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "background_cellnet.hpp"
#include "cellnet/sim/world.hpp"
#include "netns_hosts.hpp"
#include "run_command.hpp"
#include "split_cells.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;

const std::vector<std::string> CONTROLLERS{"arm", "mobile", "trajectory", "tracking"};

/// Parts unloaded so far in the world of `cell` (0 before it exists).
std::uint32_t delivered_so_far(const std::string& cell) {
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  return world.attached() ? world.snapshot().delivered : 0;
}

/// One controller of the carrying cell on its host: `cellnet run --part CONTROLLER --transport dds` there.
/// Its log is named `log` in `dir` (which holds `dds.xml`).
std::unique_ptr<BackgroundCellnet> start_carrying_part(const NetnsHosts& hosts, std::size_t i, const std::string& cell,
                                                       const std::filesystem::path& dir, const std::string& extra,
                                                       const std::string& log) {
  std::vector<std::string> args{"netns", "exec", hosts.host(i), std::string(CELLNET_BINARY_DIR) + "/bin/cellnet",
                                "run", source_path("configs/carrying-sim.yaml"), "--part", CONTROLLERS[i],
                                "--transport", "dds", "--log-commands", "--set", "cell=" + cell, "--set",
                                "split.dds.config=" + (dir / "dds.xml").string()};
  std::istringstream more(extra + SLOW_BUILD_SETS);
  for (std::string word; more >> word;) args.push_back(word);
  return std::make_unique<BackgroundCellnet>(args, dir, log, false, "/usr/sbin/ip");
}

/// The carrying cell's four controllers, one per host, with `extra` (`--set` words) after the common arguments.
std::vector<std::unique_ptr<BackgroundCellnet>> start_carrying_cell_on_hosts(const NetnsHosts& hosts,
                                                                             const std::string& cell,
                                                                             const std::filesystem::path& dir,
                                                                             const std::string& extra) {
  write_file(dir, "dds.xml", hosts.dds_config());
  sim::remove_world(cell);
  std::vector<std::unique_ptr<BackgroundCellnet>> parts;
  for (std::size_t i = 0; i < CONTROLLERS.size(); ++i) {
    parts.push_back(start_carrying_part(hosts, i, cell, dir, extra, CONTROLLERS[i]));
  }
  return parts;
}

/// Every log of `parts` (stdout and stderr), one after the other.
std::string all_logs_of(const std::vector<std::unique_ptr<BackgroundCellnet>>& parts) {
  std::string text;
  for (const auto& p : parts) text += p->out() + p->err();
  return text;
}

/// Waits until every part is delivered and the cell is idle with nothing in flight (also after a kill: the
/// counts are of the runs up now), then stops the controllers;
/// returns their logs (stdout), one after the other, with `earlier` (the logs of controllers killed on the way)
/// first.
std::string finish_carrying_run(std::vector<std::unique_ptr<BackgroundCellnet>>& parts, const std::string& cell,
                                const std::filesystem::path& dir, const std::string& earlier = {}) {
  const bool delivered = eventually([&] { return delivered_so_far(cell) == 3; }, std::chrono::seconds(300));
  EXPECT_TRUE(delivered) << all_logs_of(parts);
  // Idle twice in a row with the same counts, sent == received, as the launcher decides it.
  const bool idle = delivered && wait_for_balanced_census(cell, CONTROLLERS, dir, std::chrono::seconds(120));
  EXPECT_TRUE(idle) << all_logs_of(parts);
  for (const auto& p : parts) p->signal(SIGTERM);
  std::string logs = earlier;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(parts[i]->wait(), 0) << CONTROLLERS[i] << "\n" << parts[i]->out() << parts[i]->err();
    logs += parts[i]->out();
  }
  sim::remove_world(cell);
  return logs;
}

/// Runs the carrying cell with one controller per host until every part is delivered and the cell is idle with
/// nothing in flight; returns the controllers' logs, one after the other.
std::string run_carrying_cell_on_hosts(const NetnsHosts& hosts, const std::string& cell) {
  const auto dir = scratch_dir();
  auto parts = start_carrying_cell_on_hosts(hosts, cell, dir, "--set split.lease_s=5");
  const std::string logs = finish_carrying_run(parts, cell, dir);
  EXPECT_EQ(logs.find("controller_lost"), std::string::npos) << logs;
  return logs;
}

TEST(CliSplitHosts, CarryingCellOnFourHostsSendsEveryDeviceTheSameCommandsAsTheWholeCell) {
  NetnsHosts hosts(CONTROLLERS.size());
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const std::string whole_log = run_whole_carrying_cell(unique_cell("hosts-whole"));
  const std::string split_log = run_carrying_cell_on_hosts(hosts, unique_cell("hosts"));
  expect_same_commands_per_device(whole_log, split_log);
}

TEST(CliSplitHosts, CarryingCellOnFourHostsLosingTenPercentOfPacketsStillDoesWhatTheWholeCellDoes) {
  NetnsHosts hosts(CONTROLLERS.size());
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  for (std::size_t i = 0; i < hosts.size(); ++i) ASSERT_TRUE(hosts.drop_randomly(i, 10)) << "nftables in " << hosts.host(i);
  const std::string whole_log = run_whole_carrying_cell(unique_cell("loss-whole"));
  const std::string split_log = run_carrying_cell_on_hosts(hosts, unique_cell("loss"));
  expect_same_commands_per_device(whole_log, split_log);
}

/// The seed of a test's random choices: CELLNET_TEST_SEED when set (to run a failure again), else a fresh one.
unsigned test_seed() {
  if (const char* given = std::getenv("CELLNET_TEST_SEED")) return static_cast<unsigned>(std::strtoul(given, nullptr, 10));
  return static_cast<unsigned>(std::random_device{}());
}

/// Waits until every log of `parts` but `except`'s holds `what` (the name of the one it is about put in for NAME).
bool each_other_logs(const std::vector<std::unique_ptr<BackgroundCellnet>>& parts, std::size_t except,
                     const std::string& what, std::chrono::seconds limit) {
  return eventually(
      [&] {
        for (std::size_t i = 0; i < parts.size(); ++i) {
          if (i != except && parts[i]->out().find(what) == std::string::npos) return false;
        }
        return true;
      },
      limit);
}

TEST(CliSplitHosts, CarryingCellOnFourHostsResumesAControllerKilledAtARandomMomentAndDeliversEveryPartOnce) {
  NetnsHosts hosts(CONTROLLERS.size());
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const unsigned seed = test_seed();
  std::mt19937 random(seed);
  const std::size_t victim = std::uniform_int_distribution<std::size_t>(0, CONTROLLERS.size() - 1)(random);
  const int delay_ms = std::uniform_int_distribution<int>(0, 15000)(random);
  std::cout << "seed " << seed << " (CELLNET_TEST_SEED=" << seed << " runs it again): controller "
            << CONTROLLERS[victim] << " killed " << delay_ms << " ms after the cell's first command\n";
  SCOPED_TRACE("seed " + std::to_string(seed) + ": " + CONTROLLERS[victim] + " killed after " +
               std::to_string(delay_ms) + " ms");
  const std::string whole_log = run_whole_carrying_cell(unique_cell("kill-whole"));
  const std::string cell = unique_cell("hostkill");
  const auto dir = scratch_dir();
  // Each device in its own process outlives its killed controller, as a robot outlives a crashed controller,
  // and serves the resumed one; the long heartbeat lets it go on with its command while its controller is
  // down (a loaded machine takes seconds to start one in its namespace). The others hold theirs meanwhile.
  std::string extra = "--set split.lease_s=2 --set limits.heartbeat_s=20 --set journal=" + (dir / "carrying.journal").string();
  for (const char* device : {"vision", "arm", "mobile", "mobile_trajectory", "mobile_tracking"}) {
    extra += " --set devices." + std::string(device) + ".mode=process";
  }
  auto parts = start_carrying_cell_on_hosts(hosts, cell, dir, extra);
  ASSERT_TRUE(eventually([&] { return all_logs_of(parts).find("command 1 to ") != std::string::npos; },
                         std::chrono::seconds(120)))
      << all_logs_of(parts);
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  parts[victim]->signal(SIGKILL);
  parts[victim]->wait();
  const std::string killed_log = parts[victim]->out();
  const std::string lost = "ALARM controller_lost." + CONTROLLERS[victim];
  ASSERT_TRUE(each_other_logs(parts, victim, lost, std::chrono::seconds(60))) << all_logs_of(parts);
  EXPECT_TRUE(std::filesystem::exists(dir / ("carrying." + CONTROLLERS[victim] + ".journal")));
  parts[victim] = start_carrying_part(hosts, victim, cell, dir, extra + " --resume", CONTROLLERS[victim] + "-resumed");
  ASSERT_TRUE(each_other_logs(parts, victim, "controller " + CONTROLLERS[victim] + " is back", std::chrono::seconds(120)))
      << all_logs_of(parts);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == victim) continue;
    const auto ack = run_cellnet("ack " + cell + "." + CONTROLLERS[i] + " controller_lost." + CONTROLLERS[victim], dir);
    EXPECT_EQ(ack.exit_code, 0) << CONTROLLERS[i] << ": " << ack.out << ack.err;
  }
  EXPECT_TRUE(each_other_logs(parts, victim, "CONTINUE: every controller_lost alarm is acknowledged",
                              std::chrono::seconds(60)))
      << all_logs_of(parts);
  const std::string logs = finish_carrying_run(parts, cell, dir, killed_log);
  EXPECT_NE(parts[victim]->out().find("carrying." + CONTROLLERS[victim] + ".journal ("), std::string::npos)
      << "resumed from its own journal\n" << parts[victim]->out();
  // Every part delivered once, no command to any device twice (nor lost): each device got what it gets in the
  // whole cell, across the kill.
  expect_same_commands_per_device(whole_log, logs);
  EXPECT_EQ(logs.find("ALARM failed:"), std::string::npos) << "no command failed by the kill\n" << logs;
}

/// The simulated robots' poses (the mobile robot on the floor, the arm's tool over the table), to see they stand.
std::string robot_poses(const std::string& cell) {
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  if (!world.attached()) return error;
  const auto s = world.snapshot();
  std::ostringstream out;
  out << "mobile " << s.mobile.x_mm << " " << s.mobile.y_mm << " " << s.mobile.theta_rad << ", tool "
      << s.hand.tool_x_mm << " " << s.hand.tool_y_mm << " " << s.hand.tool_z_mm;
  return out.str();
}

TEST(CliSplitHosts, CarryingCellOnFourHostsCutOffOneHostForThreeSecondsHoldsEveryDeviceAndAfterTheAckDeliversEveryPart) {
  NetnsHosts hosts(CONTROLLERS.size());
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const std::string whole_log = run_whole_carrying_cell(unique_cell("cut-whole"));
  const std::string cell = unique_cell("hostcut4");
  const auto dir = scratch_dir();
  constexpr double LEASE_S = 2.0;
  auto parts = start_carrying_cell_on_hosts(hosts, cell, dir, "--set split.lease_s=2");
  // The mobile robot's host is cut while it drives to the depository (its first MOVE_TO).
  const std::size_t cut = 1;
  ASSERT_EQ(CONTROLLERS[cut], "mobile");
  ASSERT_TRUE(eventually([&] { return parts[cut]->out().find("to mobile: MOVE_TO (") != std::string::npos; },
                         std::chrono::seconds(240)))
      << all_logs_of(parts);
  ASSERT_TRUE(hosts.cut(cut)) << "nftables in " << hosts.host(cut);
  const auto cut_at = std::chrono::steady_clock::now();
  const bool lost = each_other_logs(parts, cut, "ALARM controller_lost.mobile", std::chrono::seconds(60));
  const double detected = std::chrono::duration<double>(std::chrono::steady_clock::now() - cut_at).count();
  // The figure the README quotes; not asserted tightly, the machine is shared.
  std::cout << "controller_lost.mobile raised on the three others " << detected << " s after the cut (lease "
            << LEASE_S << " s: " << detected / LEASE_S << " leases)\n";
  RecordProperty("detection_s", std::to_string(detected));
  const bool lost_others = eventually(
      [&] {
        const std::string log = parts[cut]->out();
        for (std::size_t i = 0; i < parts.size(); ++i) {
          if (i != cut && log.find("ALARM controller_lost." + CONTROLLERS[i]) == std::string::npos) return false;
        }
        return true;
      },
      std::chrono::seconds(60));
  // Every controller holds its devices: the robots stand where they were while the host is away.
  const std::string held_poses = robot_poses(cell);
  std::this_thread::sleep_until(cut_at + std::chrono::seconds(3));
  EXPECT_TRUE(hosts.reconnect(cut));
  ASSERT_TRUE(lost) << all_logs_of(parts);
  ASSERT_TRUE(lost_others) << parts[cut]->out();
  EXPECT_LT(detected, 10.0);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_NE(parts[i]->out().find("HOLD CELL: every device told to hold its motion"), std::string::npos)
        << CONTROLLERS[i] << "\n" << parts[i]->out();
  }
  ASSERT_TRUE(each_other_logs(parts, cut, "controller mobile is back", std::chrono::seconds(120))) << all_logs_of(parts);
  ASSERT_TRUE(eventually(
      [&] {
        const std::string log = parts[cut]->out();
        for (std::size_t i = 0; i < parts.size(); ++i) {
          if (i != cut && log.find("controller " + CONTROLLERS[i] + " is back") == std::string::npos) return false;
        }
        return true;
      },
      std::chrono::seconds(120)))
      << parts[cut]->out();
  EXPECT_EQ(robot_poses(cell), held_poses) << "a robot moved while its controller held it";
  // The operator acks, on each controller, what it raised.
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t j = 0; j < parts.size(); ++j) {
      if ((i == cut) == (j == cut)) continue;
      const auto ack = run_cellnet("ack " + cell + "." + CONTROLLERS[i] + " controller_lost." + CONTROLLERS[j], dir);
      EXPECT_EQ(ack.exit_code, 0) << CONTROLLERS[i] << ": " << ack.out << ack.err;
    }
  }
  EXPECT_TRUE(each_other_logs(parts, parts.size(), "CONTINUE: every controller_lost alarm is acknowledged",
                              std::chrono::seconds(60)))
      << all_logs_of(parts);
  const std::string logs = finish_carrying_run(parts, cell, dir);
  // Every part delivered, no command lost or sent twice: the held commands went on where they were.
  expect_same_commands_per_device(whole_log, logs);
  EXPECT_EQ(logs.find("ALARM failed:"), std::string::npos) << "no held command failed\n" << logs;
  EXPECT_EQ(logs.find("ALARM timeout:"), std::string::npos) << "no held command timed out\n" << logs;
}

/// How a part of the handover cell starts on its host (`left` on the first, `right` on the second), with the
/// Cyclone configuration `dds_xml`.
std::function<PartCommand(const std::string&)> part_on_its_host(const NetnsHosts& hosts, const std::string& dds_xml) {
  return [&hosts, dds_xml](const std::string& part) {
    const std::size_t host = part == "left" ? 0 : 1;
    return PartCommand{{"netns", "exec", hosts.host(host), std::string(CELLNET_BINARY_DIR) + "/bin/cellnet", "run",
                        "cell.yaml", "--part", part, "--transport", "dds", "--log-commands", "--set",
                        "split.dds.config=" + dds_xml, "--set", "split.lease_s=2"},
                       "/usr/sbin/ip"};
  };
}

TEST(CliSplitHosts, AControllerKilledOnItsHostResumesFromItsJournalAndTheCellCompletes) {
  NetnsHosts hosts(2);
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const auto dir = scratch_dir();
  const std::string dds_xml = write_file(dir, "dds.xml", hosts.dds_config());
  expect_killed_part_resumes_and_cell_completes(dir, unique_cell("hostresume"), part_on_its_host(hosts, dds_xml));
}

TEST(CliSplitHosts, AReloadOfPartsOnTwoHostsSwapsBothOrNoneAndALostPartIsARefusal) {
  NetnsHosts hosts(2);
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const auto dir = scratch_dir();
  const std::string dds_xml = write_file(dir, "dds.xml", hosts.dds_config());
  expect_parts_started_one_by_one_reload_together(dir, unique_cell("hostreload"), part_on_its_host(hosts, dds_xml));
}

/// The gate messages `cell` (a part) has received so far, from its status (0 while it is not up).
std::uint64_t gates_received(const std::string& cell, const std::filesystem::path& dir) {
  const auto s = run_cellnet("status " + cell + " --json", dir);
  if (s.exit_code != 0) return 0;
  return json::parse(s.out, nullptr, false).value("split", json::object()).value("gates_received", std::uint64_t{0});
}

TEST(CliSplitHosts, AHostCutOffForThreeSecondsIsLostToTheOthersWhichHoldTheirDevicesAndAfterTheAckTheTaskFinishes) {
  NetnsHosts hosts(2);
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const auto dir = scratch_dir();
  const std::string dds_xml = write_file(dir, "dds.xml", hosts.dds_config());
  // Cut while a's WORK runs: the hold keeps it (the net's branch for its failure is never taken), and it goes
  // on once the alarm is acked.
  const std::string cell = write_retrying_handover_cell(dir, unique_cell("hostcut"));
  sim::remove_world(cell);
  const std::vector<std::string> parts{"left", "right"};
  std::vector<std::unique_ptr<BackgroundCellnet>> run;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    run.push_back(std::make_unique<BackgroundCellnet>(
        std::vector<std::string>{"netns", "exec", hosts.host(i), std::string(CELLNET_BINARY_DIR) + "/bin/cellnet",
                                 "run", "cell.yaml", "--part", parts[i], "--transport", "dds", "--log-commands",
                                 "--set", "split.dds.config=" + dds_xml, "--set", "split.lease_s=2"},
        dir, parts[i], false, "/usr/sbin/ip"));
  }
  const auto logs = [&] { return run[0]->out() + run[0]->err() + run[1]->out() + run[1]->err(); };
  // Up, each has had the other's gates (the DDS transport is ready both ways), and WORK runs.
  ASSERT_TRUE(eventually(
      [&] {
        return run[0]->out().find("command 1 to a: WORK") != std::string::npos &&
               gates_received(cell + ".left", dir) > 0 && gates_received(cell + ".right", dir) > 0;
      },
      std::chrono::seconds(120)))
      << logs();
  ASSERT_TRUE(hosts.cut(1)) << "nftables in " << hosts.host(1);
  const auto cut_at = std::chrono::steady_clock::now();
  const bool lost = eventually(
      [&] {
        return run[0]->out().find("ALARM controller_lost.right") != std::string::npos &&
               run[1]->out().find("ALARM controller_lost.left") != std::string::npos;
      },
      std::chrono::seconds(60));
  const double detected = std::chrono::duration<double>(std::chrono::steady_clock::now() - cut_at).count();
  std::cout << "controller_lost raised on both sides " << detected << " s after the cut (lease 2 s)\n";
  std::this_thread::sleep_until(cut_at + std::chrono::seconds(3));
  EXPECT_TRUE(hosts.reconnect(1));
  ASSERT_TRUE(lost) << logs();
  EXPECT_NE(run[0]->out().find("HOLD CELL: every device told to hold its motion"), std::string::npos) << run[0]->out();
  EXPECT_NE(run[1]->out().find("HOLD CELL: every device told to hold its motion"), std::string::npos) << run[1]->out();
  EXPECT_NE(run[0]->err().find("device a: holding its motion and its command"), std::string::npos) << run[0]->err();
  ASSERT_TRUE(eventually(
      [&] {
        return run[0]->out().find("controller right is back") != std::string::npos &&
               run[1]->out().find("controller left is back") != std::string::npos;
      },
      std::chrono::seconds(120)))
      << logs();
  EXPECT_EQ(run_cellnet("ack " + cell + ".left controller_lost.right", dir).exit_code, 0);
  EXPECT_EQ(run_cellnet("ack " + cell + ".right controller_lost.left", dir).exit_code, 0);
  const auto done =
      wait_for_status(cell + ".right", dir, [](const json& s) { return s["marking"]["b_done"] == 1; });
  EXPECT_EQ(done["marking"]["b_done"], 1) << done.dump() << "\n" << logs();
  for (auto& p : run) p->signal(SIGTERM);
  for (std::size_t i = 0; i < run.size(); ++i) EXPECT_EQ(run[i]->wait(), 0) << parts[i] << "\n" << logs();
  EXPECT_NE(run[1]->out().find("command 1 to b: CHECK (place b_work)"), std::string::npos) << run[1]->out();
  EXPECT_EQ(run[1]->out().find("failed:b_work"), std::string::npos) << run[1]->out();
  // WORK went on where the hold left it: it did not fail, and no command went out twice.
  EXPECT_NE(run[0]->out().find("CONTINUE: every controller_lost alarm is acknowledged"), std::string::npos)
      << run[0]->out();
  EXPECT_EQ(occurrences(run[0]->out(), "to a: WORK"), 1U) << run[0]->out();
  EXPECT_EQ(run[0]->out().find("failed:a_work"), std::string::npos) << run[0]->out();
  EXPECT_EQ(occurrences(run[1]->out(), "to b: CHECK"), 1U) << run[1]->out();
  sim::remove_world(cell);
}

/// Fig. 18 across two controllers: the mutex place `m` is left's; a's WORK writes `pose` while left holds it,
/// then right's shared transition takes it for b, whose CHECK expects the value a wrote.
std::string write_mutex_handover_cell(const std::filesystem::path& dir, const std::string& cell) {
  write_file(dir, "net.yaml", R"(net: mutex_handover
places:
  - {id: m, tokens: 1, mutex: true, controller: left}
  - {id: a_idle, tokens: 1, controller: left}
  - {id: a_write, controller: left, action: {device: a, command: WORK}}
  - {id: a_done, controller: left}
  - {id: b_idle, tokens: 1, controller: right}
  - {id: b_wait, controller: right}
  - {id: b_read, controller: right, action: {device: b, command: CHECK}}
  - {id: b_done, controller: right}
transitions:
  - {id: a_take, in: [a_idle, m], out: [a_write], permissive: [start], controller: left}
  - {id: a_give, in: [a_write], out: [a_done, m], controller: left}
  - {id: b_go, in: [b_idle], out: [b_wait], permissive: [place:a_done], controller: right}
  - {id: b_take, in: [b_wait, m], out: [b_read], controller: right}
  - {id: b_give, in: [b_read], out: [b_done, m], controller: right}
variables:
  - {name: pose, doubles: 2, mutex: m}
)");
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n"
                 "  - {name: a, plugin: scripted, params: {duration: 0.2, write.WORK: \"pose=1.5,2.5\"}}\n"
                 "  - {name: b, plugin: scripted, params: {duration: 0.2, expect.CHECK: \"pose=1.5,2.5\"}}\n"
                 "autostart: true\n");
  return cell;
}

/// Part `part` of the cell in `dir` on host `host`, in a /dev/shm of its own (a tmpfs in the mount namespace
/// `ip netns exec` makes), as two machines have: the cell's shared variables and control sockets cannot pass
/// between hosts through shared memory.
std::unique_ptr<BackgroundCellnet> start_part_with_own_shm(const NetnsHosts& hosts, std::size_t host,
                                                          const std::string& part, const std::string& dds_xml,
                                                          const std::filesystem::path& dir) {
  const std::string command = "mount -t tmpfs cellnet_host /dev/shm && exec " + std::string(CELLNET_BINARY_DIR) +
                              "/bin/cellnet run cell.yaml --part " + part +
                              " --transport dds --log-commands --log-level trace --set split.dds.config=" + dds_xml +
                              " --set split.lease_s=5";
  return std::make_unique<BackgroundCellnet>(
      std::vector<std::string>{"netns", "exec", hosts.host(host), "sh", "-c", command}, dir, part, false,
      "/usr/sbin/ip");
}

TEST(CliSplitHosts, AVariableWrittenUnderAMutexOnOneHostIsReadByTheNextHolderOnAnotherHost) {
  NetnsHosts hosts(2);
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const auto dir = scratch_dir();
  const std::string dds_xml = write_file(dir, "dds.xml", hosts.dds_config());
  const std::string cell = write_mutex_handover_cell(dir, unique_cell("hostmutex"));
  const std::vector<std::string> parts{"left", "right"};
  std::vector<std::unique_ptr<BackgroundCellnet>> run;
  for (std::size_t i = 0; i < parts.size(); ++i) run.push_back(start_part_with_own_shm(hosts, i, parts[i], dds_xml, dir));
  const auto logs = [&] { return run[0]->out() + run[0]->err() + run[1]->out() + run[1]->err(); };
  const bool ended = eventually(
      [&] {
        const std::string right = run[1]->out();
        return right.find("fire b_give") != std::string::npos || right.find("ALARM") != std::string::npos;
      },
      std::chrono::seconds(120));
  for (auto& p : run) p->signal(SIGTERM);
  for (std::size_t i = 0; i < run.size(); ++i) EXPECT_EQ(run[i]->wait(), 0) << parts[i] << "\n" << logs();
  ASSERT_TRUE(ended) << logs();
  EXPECT_NE(run[1]->out().find("command 1 to b: CHECK (place b_read)"), std::string::npos) << run[1]->out();
  EXPECT_EQ(run[1]->out().find("ALARM failed:b_read"), std::string::npos)
      << "b read another value than a wrote on the other host\n" << logs();
  EXPECT_NE(run[1]->out().find("fire b_give"), std::string::npos) << "b checked the value and gave m back\n" << logs();
}

TEST(CliSplitHosts, AReloadGivingTheMutexPlaceToTheOtherHostKeepsTheValueEachNextHolderReads) {
  NetnsHosts hosts(2);
  if (!hosts.made()) GTEST_SKIP() << "no network namespaces: " << hosts.why();
  const auto dir = scratch_dir();
  const std::string dds_xml = write_file(dir, "dds.xml", hosts.dds_config());
  const std::string cell = write_mutex_round_trip_cell(dir, unique_cell("hostmutexreload"));
  write_file(dir, "moved.yaml", replaced(read_all(dir / "net.yaml"), "mutex: true, controller: left",
                                         "mutex: true, controller: right"));
  const std::vector<std::string> parts{"left", "right"};
  std::vector<std::unique_ptr<BackgroundCellnet>> run;
  for (std::size_t i = 0; i < parts.size(); ++i) run.push_back(start_part_with_own_shm(hosts, i, parts[i], dds_xml, dir));
  const auto logs = [&] { return run[0]->out() + run[0]->err() + run[1]->out() + run[1]->err(); };
  ASSERT_TRUE(eventually([&] { return run[0]->out().find("command 1 to a: WORK") != std::string::npos; },
                         std::chrono::seconds(90)))
      << logs();
  // On left's host (its /dev/shm holds its control socket): m becomes right's while a holds it and its WORK
  // (30 s) has written pose; then the value a wrote must reach b on the other host through m's new owner, and
  // the value b writes must come back to a.
  // (`env nsenter ... cellnet ARGS`: with no NAME=VALUE, env runs nsenter, which runs cellnet in left's namespaces,
  // in the folder left runs in: entering a mount namespace would start at its root.)
  const std::string on_left = "nsenter -t " + std::to_string(run[0]->pid()) + " -m -n --wd='" + dir.string() + "'";
  const auto reloaded = run_cellnet("reload " + cell + ".left moved.yaml --force", dir, on_left);
  ASSERT_EQ(reloaded.exit_code, 0) << reloaded.out << reloaded.err << logs();
  EXPECT_EQ(run[1]->out().find("to b: CHECK"), std::string::npos) << "the reload came after b took m\n" << logs();
  const bool ended = eventually(
      [&] {
        const std::string left = run[0]->out();
        return left.find("fire a_finish") != std::string::npos || left.find("ALARM") != std::string::npos ||
               run[1]->out().find("ALARM") != std::string::npos;
      },
      std::chrono::seconds(180));
  for (auto& p : run) p->signal(SIGTERM);
  for (std::size_t i = 0; i < run.size(); ++i) EXPECT_EQ(run[i]->wait(), 0) << parts[i] << "\n" << logs();
  ASSERT_TRUE(ended) << logs();
  EXPECT_NE(run[0]->out().find("RELOAD generation 1"), std::string::npos) << run[0]->out();
  EXPECT_NE(run[1]->out().find("RELOAD generation 1"), std::string::npos) << run[1]->out();
  // Each holder read what the last one wrote on the other host (a failed expect fails the command).
  EXPECT_NE(run[1]->out().find("command 1 to b: CHECK"), std::string::npos) << run[1]->out();
  EXPECT_NE(run[0]->out().find("command 2 to a: VERIFY"), std::string::npos) << run[0]->out();
  EXPECT_EQ(logs().find("ALARM failed:"), std::string::npos) << logs();
  EXPECT_NE(run[0]->out().find("fire a_finish"), std::string::npos) << logs();
}

}  // namespace
}  // namespace cellnet::test
