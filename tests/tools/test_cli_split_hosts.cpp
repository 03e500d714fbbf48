// SPDX-License-Identifier: Apache-2.0
// The carrying cell split into its four controllers on four hosts (issue 15): network namespaces of this
// machine on one bridge, one `cellnet run --part CONTROLLER --transport dds` in each, Cyclone DDS configured for
// the hosts' own interface and unicast peers. Skipped, with the reason, where namespaces cannot be made.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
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

/// The census the launcher takes, through each controller's control socket: every one idle, sent == received.
std::optional<std::pair<std::uint64_t, std::uint64_t>> idle_census(const std::string& cell,
                                                                   const std::filesystem::path& dir) {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  for (const auto& c : CONTROLLERS) {
    const auto s = run_cellnet("status " + cell + "." + c + " --json", dir);
    if (s.exit_code != 0) return std::nullopt;
    const json split = json::parse(s.out, nullptr, false).value("split", json::object());
    if (!split.value("idle", false)) return std::nullopt;
    sent += split.value("gates_sent", std::uint64_t{0});
    received += split.value("gates_received", std::uint64_t{0});
  }
  if (sent != received) return std::nullopt;
  return std::pair{sent, received};
}

/// Runs the carrying cell with one controller per host until every part is delivered and the cell is idle with
/// nothing in flight; returns the controllers' logs, one after the other.
std::string run_carrying_cell_on_hosts(const NetnsHosts& hosts, const std::string& cell) {
  const auto dir = scratch_dir();
  const std::string dds_xml = write_file(dir, "dds.xml", hosts.dds_config());
  sim::remove_world(cell);
  std::vector<std::unique_ptr<BackgroundCellnet>> parts;
  for (std::size_t i = 0; i < CONTROLLERS.size(); ++i) {
    std::vector<std::string> args{"netns", "exec", hosts.host(i), std::string(CELLNET_BINARY_DIR) + "/bin/cellnet",
                                  "run", source_path("configs/carrying-sim.yaml"), "--part", CONTROLLERS[i],
                                  "--transport", "dds", "--log-commands", "--set", "cell=" + cell, "--set",
                                  "split.dds.config=" + dds_xml, "--set", "split.lease_s=5"};
    std::istringstream slow(SLOW_BUILD_SETS);
    for (std::string word; slow >> word;) args.push_back(word);
    parts.push_back(std::make_unique<BackgroundCellnet>(args, dir, CONTROLLERS[i], false, "/usr/sbin/ip"));
  }
  std::string logs;
  const auto all_logs = [&] {
    std::string text;
    for (const auto& p : parts) text += p->out() + p->err();
    return text;
  };
  const bool delivered = eventually([&] { return delivered_so_far(cell) == 3; }, std::chrono::seconds(300));
  EXPECT_TRUE(delivered) << all_logs();
  // Idle twice in a row with the same counts, as the launcher decides it.
  std::optional<std::pair<std::uint64_t, std::uint64_t>> last;
  const bool idle = delivered && eventually(
                                     [&] {
                                       const auto now = idle_census(cell, dir);
                                       const bool same = now && last && *now == *last;
                                       last = now;
                                       return same;
                                     },
                                     std::chrono::seconds(120));
  EXPECT_TRUE(idle) << all_logs();
  for (const auto& p : parts) p->signal(SIGTERM);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(parts[i]->wait(), 0) << CONTROLLERS[i] << "\n" << parts[i]->out() << parts[i]->err();
    logs += parts[i]->out();
  }
  EXPECT_EQ(logs.find("controller_lost"), std::string::npos) << logs;
  sim::remove_world(cell);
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

}  // namespace
}  // namespace cellnet::test
