// SPDX-License-Identifier: Apache-2.0
// The hand: grasp until nothing slips, release on contact, proximity arrays, and the slip fault in the
// simulated world.
#include <gtest/gtest.h>
#include <unistd.h>

#include "cellnet/hand/hand_model.hpp"
#include "cellnet/hand/hand_sim.hpp"
#include "cellnet/hand/slip_fault.hpp"

namespace cellnet::hand {
namespace {

constexpr double DT = 0.001;

GraspObject block(double angle_deg = 0, double y_mm = 0) {
  GraspObject o;
  o.present = true;
  o.length_mm = 60;  // the world's parts
  o.width_mm = 30;
  o.angle_deg = angle_deg;
  o.y_mm = y_mm;
  o.mass_kg = 0.2;
  return o;
}

void settle(HandModel& sut, const GraspObject& o, double limit_s = 10) {
  for (double t = 0; t < limit_s && !sut.settled(); t += DT) sut.step(DT, o);
}

TEST(HandModel, GraspRaisesTheForceUntilTheSlippageSignalIsZero) {
  HandModel sut;
  const auto o = block();
  sut.grasp(30);
  double peak_slip = 0;
  double t = 0;
  for (; t < 10 && !sut.settled(); t += DT) {
    sut.step(DT, o);
    peak_slip = std::max(peak_slip, sut.slip());
  }
  ASSERT_TRUE(sut.settled());
  EXPECT_EQ(sut.failure(), "");
  EXPECT_TRUE(sut.holding());
  EXPECT_NEAR(sut.opening_mm(), 30, 1e-9);  // closed on the block's width
  EXPECT_GT(peak_slip, 0.5);                // it slipped while the force was low...
  EXPECT_EQ(sut.slip(), 0);                 // ...and no longer does
  // Friction 2 * mu * F holds the weight with the margin, and not much more force than that was used.
  const double weight = 0.2 * 9.81;
  EXPECT_GE(2 * 0.5 * sut.force_n(), 1.25 * weight);
  EXPECT_LT(2 * 0.5 * sut.force_n(), 1.25 * weight + 2 * 0.5 * 40 * 0.01 + 1e-9);
}

TEST(HandModel, GraspOnNothingFails) {
  HandModel sut;
  sut.grasp(30);
  settle(sut, GraspObject{});
  EXPECT_FALSE(sut.holding());
  EXPECT_EQ(sut.failure(), "nothing between the fingers: they closed empty");
  EXPECT_EQ(sut.opening_mm(), 0);
}

TEST(HandModel, GraspFailsWhenTheForceLimitCannotHoldThePart) {
  HandModel sut;
  auto heavy = block();
  heavy.mass_kg = 5;
  sut.grasp(10);
  settle(sut, heavy);
  EXPECT_FALSE(sut.holding());
  EXPECT_NE(sut.failure().find("slips even at the grip force limit"), std::string::npos) << sut.failure();
}

TEST(HandModel, MovingDownOntoASurfaceTheSlipSignalRisesInverselyAndTheHandOpens) {
  HandModel sut;
  auto o = block();
  sut.grasp(30);
  settle(sut, o);
  ASSERT_TRUE(sut.holding());
  sut.arm_release();
  // Lowering at 10 mm/s onto a surface 3 mm below: the support force grows with the compression.
  double below = 3;
  double lowest_slip = 0;
  for (double t = 0; t < 2 && sut.holding(); t += DT) {
    below -= 10 * DT;
    o.support_n = sut.params().contact_stiffness_n_mm * std::max(0.0, -below);
    sut.step(DT, o);
    lowest_slip = std::min(lowest_slip, sut.slip());
    if (below > 0) {
      ASSERT_TRUE(sut.holding()) << "opened before contact";
    }
  }
  EXPECT_FALSE(sut.holding());
  EXPECT_LT(lowest_slip, -sut.params().release_slip);
  EXPECT_GT(below, -1.0);  // opened within a millimetre of contact
  settle(sut, o);
  EXPECT_EQ(sut.opening_mm(), sut.params().max_opening_mm);
}

TEST(HandModel, WithoutReleaseArmedContactDoesNotOpenTheHand) {
  HandModel sut;
  auto o = block();
  sut.grasp(30);
  settle(sut, o);
  o.support_n = 5;
  for (int i = 0; i < 100; ++i) sut.step(DT, o);
  EXPECT_TRUE(sut.holding());
  EXPECT_LT(sut.slip(), 0);
}

TEST(HandModel, AHeldPartWhoseFrictionFailsSlipsOut) {
  HandModel sut;
  auto o = block();
  sut.grasp(30);
  settle(sut, o);
  o.friction_scale = 0.05;
  for (double t = 0; t < 2 && sut.holding(); t += DT) sut.step(DT, o, 500);
  EXPECT_FALSE(sut.holding());
  EXPECT_TRUE(sut.dropped());
}

TEST(HandModel, ProximityArraysSeeTheOffsetAndTheEdgeAngle) {
  HandModel sut;
  const auto seen = sut.sense(block(4.0, 3.0));
  ASSERT_TRUE(seen.seen);
  EXPECT_NEAR(seen.offset_mm, 3.0, 0.05);
  EXPECT_NEAR(seen.angle_deg, 4.0, 0.05);
  int lit = 0;
  for (double d : seen.left) lit += d >= 0;
  EXPECT_EQ(lit, static_cast<int>(leds_per_finger));
  EXPECT_FALSE(sut.sense(GraspObject{}).seen);
}

class HandSimInWorld : public ::testing::Test {
 protected:
  void SetUp() override {
    cell_ = "t" + std::to_string(getpid()) + "handsim";
    sim::remove_world(cell_);
    std::string error;
    world_ = sim::World::attach({{"cell", cell_}, {"world.parts", "2"}}, error);
    ASSERT_TRUE(world_.attached()) << error;
  }
  void TearDown() override { sim::remove_world(cell_); }

  // Puts the fingertips over part `index` (0-based), at table height `z`, turned along its long edge.
  void tool_over(std::size_t index, double z) {
    world_.update([&](sim::WorldState& s) {
      s.hand.tool_known = 1;
      s.hand.tool_x_mm = s.parts[index].x_mm;
      s.hand.tool_y_mm = s.parts[index].y_mm;
      s.hand.tool_z_mm = z;
      s.hand.tool_yaw_deg = s.parts[index].angle_deg;
      s.hand.surface_kind = 1;
      s.hand.surface_below_mm = z;
    });
  }

  HandEvents run(HandSim& sut, double seconds) {
    HandEvents all;
    world_.update([&](sim::WorldState& s) {
      for (double t = 0; t < seconds; t += DT) {
        const auto e = sut.step(DT, s);
        all.taken = all.taken ? all.taken : e.taken;
        all.dropped = all.dropped ? all.dropped : e.dropped;
        all.placed = all.placed ? all.placed : e.placed;
      }
    });
    return all;
  }

  std::string cell_;
  sim::World world_;
};

TEST_F(HandSimInWorld, GraspTakesThePartBetweenTheFingersAndOpeningIsRefusedAwayFromTheTray) {
  HandSim sut(HandParams{}, 0);
  tool_over(1, 0);
  sut.grasp(30);
  const auto events = run(sut, 2);
  EXPECT_EQ(events.taken, 2u);
  const auto s = world_.snapshot();
  EXPECT_EQ(s.parts[1].state, sim::PartState::IN_HAND);
  EXPECT_EQ(s.parts[0].state, sim::PartState::AT_STATION);
  EXPECT_EQ(s.hand.held_part, 2u);
  EXPECT_NE(world_.update([&](sim::WorldState& w) { return sut.open(w); }).find("refusing to open"), std::string::npos);
  EXPECT_NE(world_.update([&](sim::WorldState& w) { return sut.arm_release(w); }).find("no mobile robot tray"),
            std::string::npos);
}

TEST_F(HandSimInWorld, GraspAboveThePartsTopFindsNothing) {
  HandSim sut(HandParams{}, 0);
  tool_over(0, sim::part_height_mm + 5);
  sut.grasp(30);
  run(sut, 2);
  EXPECT_EQ(sut.model().failure(), "nothing between the fingers: they closed empty");
  EXPECT_EQ(world_.snapshot().parts[0].state, sim::PartState::AT_STATION);
}

TEST_F(HandSimInWorld, ReleaseOnTheTrayPutsThePartOnTheMobileRobot) {
  HandSim sut(HandParams{}, 0);
  tool_over(0, 0);
  sut.grasp(30);
  run(sut, 2);
  world_.update([](sim::WorldState& s) {
    s.hand.surface_kind = 2;
    s.hand.surface_below_mm = 5;
  });
  ASSERT_EQ(world_.update([&](sim::WorldState& w) { return sut.arm_release(w); }), "");
  HandEvents events;
  for (int i = 0; i < 1000 && !events.placed; ++i) {
    world_.update([](sim::WorldState& s) { s.hand.surface_below_mm -= 0.01; });
    events = run(sut, DT);
  }
  EXPECT_EQ(events.placed, 1u);
  EXPECT_EQ(world_.snapshot().parts[0].state, sim::PartState::ON_MOBILE);
}

TEST_F(HandSimInWorld, TheFaultyPartSlipsOutDuringTransportAndIsDropped) {
  HandSim sut(HandParams{}, 1);
  tool_over(0, 0);
  sut.grasp(30);
  run(sut, 2);
  ASSERT_TRUE(sut.model().holding());
  world_.update([](sim::WorldState& s) {
    s.hand.tool_z_mm = 80;  // lifted straight up: still holds
    s.hand.surface_below_mm = 80;
  });
  EXPECT_EQ(run(sut, 0.5).dropped, 0u);
  world_.update([](sim::WorldState& s) { s.hand.tool_x_mm += 100; });  // carried away
  EXPECT_EQ(run(sut, 2).dropped, 1u);
  const auto s = world_.snapshot();
  EXPECT_EQ(s.parts[0].state, sim::PartState::DROPPED);
  EXPECT_EQ(s.dropped, 1u);
  EXPECT_EQ(s.hand.held_part, 0u);
}

TEST(SlipFault, TheDeviceKeyWinsOverTheCellWideOne) {
  const auto sut = plugin::check_params(slip_parameters(), {{"world.slip_part", "2"}, {"fault.slip_part", "3"}});
  ASSERT_TRUE(sut.ok()) << sut.message();
  EXPECT_EQ(read_slip_part(sut.values), 3u);
  EXPECT_EQ(read_slip_part(plugin::check_params(slip_parameters(), {{"world.slip_part", "2"}}).values), 2u);
}

TEST(SlipFault, PartIdThatIsNoWholeNumberIsRefusedByName) {
  const auto sut = plugin::check_params(slip_parameters(), {{"fault.slip_part", "two"}});
  ASSERT_EQ(sut.problems.size(), 1u);
  EXPECT_EQ(sut.problems[0].key, "fault.slip_part");
}

}  // namespace
}  // namespace cellnet::hand
