// SPDX-License-Identifier: Apache-2.0
// The simulated lathe and the I/O sequences on their own, driven step by step on a made-up clock.
#include <gtest/gtest.h>

#include "io_sequence.hpp"
#include "sim_lathe.hpp"
#include "unique_cell.hpp"

namespace cellnet::machine {
namespace {

class SimLatheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cell_ = test::unique_cell("lathe-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    sim::remove_world(cell_);
    std::string error;
    world_ = sim::World::attach({{"cell", cell_}, {"world.parts", "0"}, {"world.feeder_parts", "1"}}, error);
    ASSERT_TRUE(world_.attached()) << error;
    std::string lathe_error;
    sut_ = std::make_unique<SimLathe>(sim::World::attach({{"cell", cell_}}, lathe_error), LatheTimes{0.5, 8.0});
  }
  void TearDown() override { sim::remove_world(cell_); }

  /// Steps the lathe at 1 ms from `from` to `to` cell seconds.
  void run(double from, double to) {
    for (double t = from; t <= to + 1e-9; t += 0.001) sut_->step(t);
  }

  std::string cell_;
  sim::World world_;
  std::unique_ptr<SimLathe> sut_;
};

TEST_F(SimLatheTest, TheChuckClosesAfterItsTimeAndTakesTheFeedersPart) {
  sut_->step(0);
  EXPECT_EQ(sut_->input("chuck_open"), true);
  ASSERT_TRUE(sut_->set_output("chuck_close", true));
  run(0, 0.45);
  EXPECT_EQ(sut_->input("chuck_closed"), false);
  EXPECT_EQ(sut_->input("chuck_open"), false);  // the jaws are moving
  run(0.45, 0.55);
  EXPECT_EQ(sut_->input("chuck_closed"), true);
  EXPECT_EQ(sut_->input("part_in_chuck"), true);
  EXPECT_EQ(world_.snapshot().feeder_parts, 0U);
}

TEST_F(SimLatheTest, ACycleRunsOnlyWithTheChuckClosedOnAPart) {
  sut_->step(0);
  sut_->set_output("cycle_start", true);
  run(0, 10);
  EXPECT_EQ(sut_->input("cycle_running"), false);
  EXPECT_EQ(sut_->input("cycle_done"), false);
}

TEST_F(SimLatheTest, AMachinedPartLandsOnTheStationTableWhenTheChuckOpens) {
  sut_->step(0);
  sut_->set_output("chuck_close", true);
  run(0, 1);
  sut_->set_output("cycle_start", true);
  run(1, 8.9);
  EXPECT_EQ(sut_->input("cycle_running"), true);
  run(8.9, 9.1);
  EXPECT_EQ(sut_->input("cycle_done"), true);
  sut_->set_output("cycle_start", false);
  EXPECT_EQ(sut_->input("cycle_done"), false);
  EXPECT_EQ(world_.snapshot().part_count, 0U);
  sut_->set_output("chuck_close", false);
  run(9.1, 9.7);
  EXPECT_EQ(sut_->input("chuck_open"), true);
  const sim::WorldState s = world_.snapshot();
  EXPECT_EQ(s.machined, 1U);
  ASSERT_EQ(s.part_count, 1U);
  EXPECT_EQ(s.parts[0].state, sim::PartState::AT_STATION);
  EXPECT_GT(s.parts[0].x_mm, 0);
  EXPECT_LT(s.parts[0].x_mm, sim::table_width_mm);
}

TEST_F(SimLatheTest, TheJawsDoNotMoveWhileTheSpindleTurns) {
  sut_->step(0);
  sut_->set_output("chuck_close", true);
  run(0, 1);
  sut_->set_output("cycle_start", true);
  run(1, 2);
  sut_->set_output("chuck_close", false);
  run(2, 5);
  EXPECT_EQ(sut_->input("chuck_closed"), true);
  run(5, 9.6);  // the cycle ends at 9 s; then the jaws open
  EXPECT_EQ(sut_->input("chuck_open"), true);
}

TEST(IoSequence, ParsesSetsAndWaits) {
  std::string error;
  const auto steps = parse_io_sequence("chuck_close=1; wait chuck_closed, set lamp=0, wait door=0", error);
  ASSERT_TRUE(steps.has_value()) << error;
  ASSERT_EQ(steps->size(), 4U);
  EXPECT_EQ((*steps)[0].kind, IoStep::Kind::SET);
  EXPECT_TRUE((*steps)[0].value);
  EXPECT_EQ((*steps)[1].kind, IoStep::Kind::WAIT);
  EXPECT_EQ((*steps)[1].signal, "chuck_closed");
  EXPECT_TRUE((*steps)[1].value);
  EXPECT_EQ((*steps)[2].signal, "lamp");
  EXPECT_FALSE((*steps)[2].value);
  EXPECT_EQ((*steps)[3].kind, IoStep::Kind::WAIT);
  EXPECT_FALSE((*steps)[3].value);
}

TEST(IoSequence, RefusesMalformedSteps) {
  std::string error;
  EXPECT_FALSE(parse_io_sequence("chuck_close", error).has_value());
  EXPECT_NE(error.find("expected OUTPUT=0|1"), std::string::npos) << error;
  EXPECT_FALSE(parse_io_sequence("chuck_close=2", error).has_value());
  EXPECT_NE(error.find("0 or 1"), std::string::npos) << error;
  EXPECT_FALSE(parse_io_sequence("wait bad-name", error).has_value());
  EXPECT_FALSE(parse_io_sequence(" ; ", error).has_value());
}

}  // namespace
}  // namespace cellnet::machine
