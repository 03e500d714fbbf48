// SPDX-License-Identifier: Apache-2.0
// The simulated world: seeded layout, one world across real processes, and a lock that survives a holder
// killed mid-update.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cellnet/sim/world.hpp"

namespace {

using cellnet::sim::PartState;
using cellnet::sim::World;
using cellnet::sim::WorldState;

std::string unique_cell(const char* what) { return "t" + std::to_string(getpid()) + "-" + what; }

World attach(const std::string& cell, const char* parts = "3") {
  std::string error;
  World world = World::attach({{"cell", cell}, {"world.parts", parts}}, error);
  EXPECT_TRUE(world.attached()) << error;
  return world;
}

TEST(SimWorld, SeedsPartsOnTheTableWithoutOverlap) {
  WorldState state;
  World::seed(state, 7, 42);
  ASSERT_EQ(state.part_count, 7U);
  for (std::uint32_t i = 0; i < state.part_count; ++i) {
    const auto& p = state.parts[i];
    EXPECT_EQ(p.id, i + 1);
    EXPECT_EQ(p.state, PartState::AT_STATION);
    EXPECT_GE(p.angle_deg, 0.0);
    EXPECT_LT(p.angle_deg, 180.0);
    // The whole part, whatever its rotation, lies on the table.
    const double reach = std::hypot(p.length_mm, p.width_mm) / 2;
    EXPECT_GE(p.x_mm - reach, 0.0);
    EXPECT_LE(p.x_mm + reach, cellnet::sim::table_width_mm);
    EXPECT_GE(p.y_mm - reach, 0.0);
    EXPECT_LE(p.y_mm + reach, cellnet::sim::table_depth_mm);
    for (std::uint32_t j = 0; j < i; ++j) {
      const auto& q = state.parts[j];
      EXPECT_GT(std::hypot(p.x_mm - q.x_mm, p.y_mm - q.y_mm),
                (std::hypot(p.length_mm, p.width_mm) + std::hypot(q.length_mm, q.width_mm)) / 2)
          << "parts " << p.id << " and " << q.id << " may overlap";
    }
  }
  WorldState again;
  World::seed(again, 7, 42);
  EXPECT_EQ(again.parts[3].angle_deg, state.parts[3].angle_deg) << "the same seed gives the same world";
}

TEST(SimWorld, RefusesBadParameters) {
  std::string error;
  EXPECT_FALSE(World::attach({{"world.parts", "3"}}, error).attached());
  EXPECT_NE(error.find("`cell`"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(World::attach({{"cell", unique_cell("bad")}, {"world.parts", "three"}}, error).attached());
  EXPECT_NE(error.find("world.parts"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(World::attach({{"cell", unique_cell("bad")}, {"world.parts", "1000"}}, error).attached());
  EXPECT_NE(error.find("64"), std::string::npos) << error;
}

TEST(SimWorld, TwoProcessesShareOneWorld) {
  const std::string cell = unique_cell("shared");
  cellnet::sim::remove_world(cell);
  World world = attach(cell, "5");
  constexpr int ROUNDS = 20000;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::string error;
    World mine = World::attach({{"cell", cell}, {"world.parts", "9"}}, error);
    if (!mine.attached() || mine.snapshot().part_count != 5) _exit(2);  // the creator's seeding stands
    for (int i = 0; i < ROUNDS; ++i) mine.update([](WorldState& s) { ++s.delivered; });
    _exit(0);
  }
  for (int i = 0; i < ROUNDS; ++i) world.update([](WorldState& s) { ++s.delivered; });
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(world.snapshot().delivered, 2U * ROUNDS) << "an update was lost: the lock does not exclude";
  cellnet::sim::remove_world(cell);
}

TEST(SimWorld, AHolderKilledMidUpdateDoesNotWedgeTheWorld) {
  const std::string cell = unique_cell("robust");
  cellnet::sim::remove_world(cell);
  World world = attach(cell);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::string error;
    World mine = World::attach({{"cell", cell}}, error);
    mine.update([](WorldState& s) {
      s.dropped = 7;
      raise(SIGKILL);
    });
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  world.update([](WorldState& s) { ++s.dropped; });
  EXPECT_EQ(world.snapshot().dropped, 8U);
  cellnet::sim::remove_world(cell);
}

}  // namespace
