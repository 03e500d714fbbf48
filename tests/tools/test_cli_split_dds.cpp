// SPDX-License-Identifier: Apache-2.0
// A split cell over Cyclone DDS (issue 15): `--split-by controller --transport dds`, and controllers started one
// by one with `--part CONTROLLER`, on the loopback-only DDS configuration, with real plugins and processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "background_cellnet.hpp"
#include "cellnet/sim/world.hpp"
#include "run_command.hpp"
#include "split_cells.hpp"

namespace cellnet::test {
namespace {

/// A DDS domain of its own for each test process, so tests run side by side do not discover each other.
std::string dds_domain() { return std::to_string(1 + getpid() % 200); }
/// Over DDS; a lease longer than the default 1 s, so a controller starved for a second on this shared machine is
/// not taken for lost (the kill test below keeps the default).
std::string dds_sets() { return " --transport dds --set split.lease_s=5 --set split.dds.domain=" + dds_domain(); }

TEST(CliSplitDds, CarryingTaskSplitOverDdsSendsEveryDeviceTheSameCommandsAsTheWholeCell) {
  expect_split_carrying_cell_does_what_the_whole_does("ddscarry", dds_sets());
}

TEST(CliSplitDds, CarryingTaskSplitOverDdsReloadsWhileItRunsAndARefusalByOneControllerSwapsNone) {
  expect_split_carrying_cell_reloads_while_it_runs("ddsreload", dds_sets());
}

TEST(CliSplitDds, AReloadOfTheSplitCellOverDdsSwapsEveryControllerOrIsRefusedWithEachReason) {
  expect_split_handover_cell_reloads_while_it_runs("ddssplitreload", dds_sets());
}

/// How a part of the handover cell starts on its own on this machine (loopback DDS, lease 2 s).
PartCommand loopback_part(const std::string& part) {
  return {{"run", "cell.yaml", "--part", part, "--transport", "dds", "--log-commands", "--set",
           "split.dds.domain=" + dds_domain(), "--set", "split.lease_s=2"},
          {}};
}

TEST(CliSplitDds, AReloadOfPartsStartedOneByOneSwapsBothOrNoneAndALostPartIsARefusal) {
  const auto dir = scratch_dir();
  expect_parts_started_one_by_one_reload_together(dir, unique_cell("ddslonereload"), loopback_part);
}

TEST(CliSplitDds, AnUnhandledAlarmOfAPartStartedOnItsOwnStopsTheOtherPartsDevicesUntilAcked) {
  const auto dir = scratch_dir();
  // b's CHECK fails, and the net has no branch for it: right stops, and tells left over DDS (no launcher).
  const std::string cell = write_handover_cell(dir, unique_cell("ddslonestop"), ", fail.CHECK: 1");
  sim::remove_world(cell);
  auto part = [&](const std::string& name) {
    return std::make_unique<BackgroundCellnet>(loopback_part(name).args, dir, name);
  };
  auto left = part("left");
  auto right = part("right");
  const auto logs = [&] { return left->out() + left->err() + right->out() + right->err(); };
  ASSERT_TRUE(eventually(
      [&] {
        return left->out().find("STOP CELL: controller right raised unhandled alarm failed:b_work") !=
               std::string::npos;
      },
      std::chrono::seconds(90)))
      << logs();
  EXPECT_NE(right->out().find("STOP CELL: every device told to stop, in every controller"), std::string::npos)
      << right->out();
  const auto ack = run_cellnet("ack " + cell + ".left failed:b_work", dir);
  EXPECT_EQ(ack.exit_code, 0) << ack.out << ack.err;
  const auto not_raised = run_cellnet("ack " + cell + ".left failed:b_work", dir);
  EXPECT_NE(not_raised.exit_code, 0) << "acknowledged once only\n" << not_raised.out << not_raised.err;
  left->signal(SIGTERM);
  right->signal(SIGTERM);
  EXPECT_EQ(left->wait(), 0) << logs();
  right->wait();
  sim::remove_world(cell);
}

TEST(CliSplitDds, SharedTransitionSignalAndVariableCrossOverDdsAndAnOrderlyEndRaisesNoLoss) {
  const auto dir = scratch_dir();
  const std::string cell = write_handover_cell(dir, unique_cell("ddshandover"), "");
  const auto r = run_cellnet("run cell.yaml --until-idle --split-by controller --log-commands" + dds_sets(), dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("gates between them over DDS (domain " + dds_domain() + ")"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[right] command 1 to b: CHECK (place b_work)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: b_done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exit codes: left 0 right 0"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("controller_lost"), std::string::npos) << "controllers that stop in order are not lost\n"
                                                              << r.out;
  sim::remove_world(cell);
}

TEST(CliSplitDds, AControllerKilledRaisesControllerLostOnTheOtherWhichStopsUntilAcked) {
  const auto dir = scratch_dir();
  // b's CHECK takes long, so `right` is busy when `left` is killed.
  const std::string cell = write_handover_cell(dir, unique_cell("ddskill"), ", duration.CHECK: 60");
  sim::remove_world(cell);
  const std::vector<std::string> dds{"--transport", "dds", "--set", "split.dds.domain=" + dds_domain(),
                                     "--log-commands"};
  auto args = [&](const std::string& part) {
    std::vector<std::string> a{"run", "cell.yaml", "--part", part};
    a.insert(a.end(), dds.begin(), dds.end());
    return a;
  };
  BackgroundCellnet left(args("left"), dir, "left");
  BackgroundCellnet right(args("right"), dir, "right");
  ASSERT_TRUE(eventually([&] { return right.out().find("command 1 to b: CHECK") != std::string::npos; },
                         std::chrono::seconds(60)))
      << "the handover crossed over DDS\n"
      << left.out() << left.err() << right.out() << right.err();
  left.signal(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually([&] { return right.out().find("ALARM controller_lost.left") != std::string::npos; }))
      << right.out() << right.err();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  // The figure the README quotes (lease 1 s); not asserted tightly, the machine is shared.
  std::cout << "controller_lost detected " << seconds << " s after kill -9 (lease 1 s)\n";
  RecordProperty("detection_s", std::to_string(seconds));
  EXPECT_LT(seconds, 10.0);
  EXPECT_NE(right.out().find("HOLD CELL: every device told to hold its motion"), std::string::npos) << right.out();
  const auto ack = run_cellnet("ack " + cell + ".right controller_lost.left", dir);
  EXPECT_EQ(ack.exit_code, 0) << ack.out << ack.err;
  right.signal(SIGTERM);
  EXPECT_EQ(right.wait(), 0) << right.out() << right.err();
  left.wait();
  sim::remove_world(cell);
}

TEST(CliSplitDds, AControllerKilledMidCommandResumesFromItsOwnJournalRejoinsAndTheCellCompletes) {
  const auto dir = scratch_dir();
  expect_killed_part_resumes_and_cell_completes(dir, unique_cell("ddsresume"), loopback_part);
}

TEST(CliSplitDds, ABadSplitSectionIsRefusedWithItsLineAndTransportNeedsASplit) {
  const auto dir = scratch_dir();
  write_handover_cell(dir, unique_cell("ddsrefused"), "");
  const auto bad = run_cellnet("run cell.yaml --split-by controller --set split.transport=udp", dir);
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("unknown `split.transport` 'udp' (expected shm or dds)"), std::string::npos) << bad.err;
  const auto domain = run_cellnet("run cell.yaml --split-by controller --set split.dds.domain=999", dir);
  EXPECT_EQ(domain.exit_code, 1) << domain.out << domain.err;
  EXPECT_NE(domain.err.find("`split.dds.domain` must be a whole number from 0 to 230"), std::string::npos)
      << domain.err;
  const auto whole = run_cellnet("run cell.yaml --transport dds", dir);
  EXPECT_EQ(whole.exit_code, 2) << whole.out << whole.err;
  EXPECT_NE(whole.err.find("--transport is for a split cell"), std::string::npos) << whole.err;
}

}  // namespace
}  // namespace cellnet::test
