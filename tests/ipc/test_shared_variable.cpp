// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/shared_variable.hpp"
#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::make_segment;
using testing::SharedWords;
using testing::unique_segment;
using testing::wait_child;

/// The mobile robot's pose as the paper's controllers share it.
struct Pose {
  double x = 0;
  double y = 0;
  double heading = 0;
  double stamp = 0;
};

std::span<const std::byte> bytes_of(const Pose& pose) {
  return std::as_bytes(std::span<const Pose, 1>(&pose, 1));
}

constexpr EndpointId trajectory_controller = 1;
constexpr EndpointId target_tracking_controller = 2;

TEST(SharedVariable, DefineRefusesADuplicateNameAndATooLargeValue) {
  auto sut = std::make_unique<CellVariables>();
  EXPECT_GE(sut->define("mobile.subgoal", 1, sizeof(Pose)), 0);
  EXPECT_EQ(sut->define("mobile.subgoal", 1, sizeof(Pose)), -1);
  EXPECT_EQ(sut->define("big", 1, max_variable_size + 1), -1);
  EXPECT_EQ(sut->define(std::string(max_variable_name + 1, 'n'), 1, 8), -1);
}

TEST(SharedVariable, WriteByTheHolderIsVisibleToReaders) {
  auto sut = std::make_unique<CellVariables>();
  const int cell = sut->define("mobile.location", 4, sizeof(Pose));
  sut->set_holder(cell, trajectory_controller);
  ASSERT_EQ(sut->write(cell, trajectory_controller, bytes_of(Pose{1, 2, 3, 4})), VariableWriteStatus::OK);
  Pose read_back;
  const std::uint64_t version = sut->read(cell, std::as_writable_bytes(std::span<Pose, 1>(&read_back, 1)));
  EXPECT_EQ(version, 1U);
  EXPECT_EQ(read_back.heading, 3);
  EXPECT_EQ(sut->refused_writes(cell), 0U);
}

TEST(SharedVariable, StoreOfAHandedOverValueTakesOnlyANewerHandoverWhoeverHolds) {
  auto sut = std::make_unique<CellVariables>();
  const int cell = sut->define("mobile.subgoal", 4, sizeof(Pose));
  sut->set_holder(cell, target_tracking_controller);
  EXPECT_TRUE(sut->store(cell, 2, bytes_of(Pose{5, 6, 7, 8})));
  EXPECT_EQ(sut->handovers(cell), 2U);
  // A copy of an older hand-over (late over the network) or of this one again changes nothing.
  EXPECT_FALSE(sut->store(cell, 1, bytes_of(Pose{1, 1, 1, 1})));
  EXPECT_FALSE(sut->store(cell, 2, bytes_of(Pose{1, 1, 1, 1})));
  EXPECT_FALSE(sut->store(cell, 3, bytes_of(Pose{}).first(8)));
  Pose read_back;
  (void)sut->read(cell, std::as_writable_bytes(std::span<Pose, 1>(&read_back, 1)));
  EXPECT_EQ(read_back.x, 5);
  EXPECT_EQ(sut->count_handover(cell), 3U);
  EXPECT_EQ(sut->handovers(cell), 3U);
}

TEST(SharedVariable, WriteWithoutTheMutexTokenIsRefusedAndCounted) {
  auto sut = std::make_unique<CellVariables>();
  const int cell = sut->define("mobile.location", 4, sizeof(Pose));
  EXPECT_EQ(sut->write(cell, trajectory_controller, bytes_of(Pose{})), VariableWriteStatus::NOT_HOLDER);
  sut->set_holder(cell, target_tracking_controller);
  EXPECT_EQ(sut->write(cell, trajectory_controller, bytes_of(Pose{})), VariableWriteStatus::NOT_HOLDER);
  sut->clear_holder(cell);
  EXPECT_EQ(sut->write(cell, target_tracking_controller, bytes_of(Pose{})), VariableWriteStatus::NOT_HOLDER);
  EXPECT_EQ(sut->refused_writes(cell), 3U);
}

TEST(SharedVariable, WriteOfTheWrongSizeIsRefused) {
  auto sut = std::make_unique<CellVariables>();
  const int cell = sut->define("mobile.location", 4, sizeof(Pose));
  sut->set_holder(cell, trajectory_controller);
  const double too_small = 1;
  EXPECT_EQ(sut->write(cell, trajectory_controller, std::as_bytes(std::span<const double, 1>(&too_small, 1))),
            VariableWriteStatus::WRONG_SIZE);
}

// Two controller processes share mobile.location; only the one the engine records as holder may write, and a
// reader never sees a torn pose.
TEST(SharedVariable, OnlyTheHolderProcessWritesAndReadersSeeWholeSnapshots) {
  const std::string name = unique_segment("vars");
  CellSegment segment = make_segment(name);
  CellVariables& variables = segment.layout().variables;
  const int cell = variables.define("mobile.location", 4, sizeof(Pose));
  ASSERT_GE(cell, 0);
  SharedWords shared;  // [0] refused writes by the intruder, [1] stop, [2] ok writes by the holder
  variables.set_holder(cell, trajectory_controller);  // the P transition fired for the trajectory controller
  const pid_t holder = fork_child([&] {
    auto attached = CellSegment::attach(name);
    CellVariables& mine = attached->layout().variables;
    const int index = mine.find("mobile.location");
    for (double k = 1; shared[1].load() == 0; ++k) {
      if (mine.write(index, trajectory_controller, bytes_of(Pose{k, k, k, k})) == VariableWriteStatus::OK) {
        shared[2].fetch_add(1);
      }
    }
    return 0;
  });
  const pid_t intruder = fork_child([&] {
    auto attached = CellSegment::attach(name);
    CellVariables& mine = attached->layout().variables;
    const int index = mine.find("mobile.location");
    for (int i = 0; i < 1000; ++i) {
      if (mine.write(index, target_tracking_controller, bytes_of(Pose{-1, -1, -1, -1})) ==
          VariableWriteStatus::NOT_HOLDER) {
        shared[0].fetch_add(1);
      }
    }
    return 0;
  });
  EXPECT_EQ(wait_child(intruder), 0);
  int torn = 0;
  int intruded = 0;
  for (int i = 0; i < 200000 || shared[2].load() == 0; ++i) {
    Pose pose;
    variables.read(cell, std::as_writable_bytes(std::span<Pose, 1>(&pose, 1)));
    torn += (pose.x != pose.y || pose.y != pose.heading || pose.heading != pose.stamp) ? 1 : 0;
    intruded += pose.x < 0 ? 1 : 0;
  }
  shared[1].store(1);
  EXPECT_EQ(wait_child(holder), 0);
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(intruded, 0);
  EXPECT_EQ(shared[0].load(), 1000U);
  EXPECT_EQ(variables.refused_writes(cell), 1000U);
  EXPECT_GT(shared[2].load(), 0U);
}

TEST(SharedVariable, ProcessesDefiningTheSameNamesAtOnceGetOneCellEach) {
  // The parts of a split cell started (or reloaded) together define their net's variables in one table.
  constexpr int PROCESSES = 3;
  constexpr int NAMES = 24;
  const auto name_of = [](int k) { return "part.variable" + std::to_string(k); };
  for (int round = 0; round < 60; ++round) {
    const std::string segment_name = unique_segment("vardef");
    CellSegment segment = make_segment(segment_name);
    SharedWords shared;  // [0] go
    std::vector<pid_t> parts;
    for (int p = 0; p < PROCESSES; ++p) {
      parts.push_back(fork_child([&, p] {
        auto attached = CellSegment::attach(segment_name);
        if (!attached.ok()) return 2;
        CellVariables& mine = attached.value().layout().variables;
        while (shared[0].load() == 0) cpu_relax();
        std::vector<int> got(NAMES);
        for (int i = 0; i < NAMES; ++i) {
          const int k = (p % 2 == 0) ? i : NAMES - 1 - i;  // some from the front, some from the back
          got[k] = mine.find_or_define(name_of(k), static_cast<std::uint32_t>(k), 8 * (1 + k % 4));
          if (got[k] < 0) return 3;
        }
        for (int k = 0; k < NAMES; ++k) {
          if (mine.find(name_of(k)) != got[k]) return 4;  // another cell of the same name came first
        }
        return 0;
      }));
    }
    shared[0].store(1);
    for (pid_t p : parts) EXPECT_EQ(wait_child(p), 0) << "round " << round;
    CellVariables& variables = segment.layout().variables;
    EXPECT_EQ(variables.defined_count(), static_cast<std::size_t>(NAMES)) << "round " << round;
    for (int k = 0; k < NAMES; ++k) {
      const int cell = variables.find(name_of(k));
      ASSERT_GE(cell, 0) << name_of(k);
      EXPECT_EQ(variables.size(cell), static_cast<std::size_t>(8 * (1 + k % 4)));
    }
  }
}

}  // namespace
}  // namespace cellnet::ipc
