// SPDX-License-Identifier: Apache-2.0
// The hand's simulation backend behind the GripperBackend seam: HandSim on the cell's simulated world,
// sub-stepped at the hand's servo rate.
#include <utility>

#include "cellnet/hand/gripper_backend.hpp"
#include "cellnet/hand/hand_sim.hpp"
#include "cellnet/sim/world.hpp"

namespace cellnet::hand {
namespace {

constexpr double CONTROL_PERIOD_S = 0.001;  // the hand's servo rate

class SimGripper final : public GripperBackend {
 public:
  SimGripper(sim::World world, const HandParams& hand, std::uint32_t slip_part)
      : world_(std::move(world)), sim_(hand, slip_part) {}

  std::string open() override {
    return world_.update([&](sim::WorldState& s) { return sim_.open(s); });
  }
  void close() override { sim_.close(); }
  void grasp(double max_force_n) override { sim_.grasp(max_force_n); }
  std::string arm_release() override {
    return world_.update([&](sim::WorldState& s) { return sim_.arm_release(s); });
  }

  GripperState step(double dt) override {
    // Sub-stepped at the servo rate, so the result does not depend on how often the host calls.
    GripperState out;
    residual_s_ += dt;
    world_.update([&](sim::WorldState& s) {
      for (; residual_s_ >= CONTROL_PERIOD_S; residual_s_ -= CONTROL_PERIOD_S) {
        const auto e = sim_.step(CONTROL_PERIOD_S, s);
        out.dropped = out.dropped ? out.dropped : e.dropped;
      }
    });
    const HandModel& model = sim_.model();
    out.holding = model.holding();
    out.slip = model.slip();
    out.force_n = model.force_n();
    out.opening_mm = model.opening_mm();
    out.settled = model.settled();
    out.failure = model.failure();
    return out;
  }

  [[nodiscard]] bool needs_stepping() const override { return sim_.model().holding(); }

 private:
  sim::World world_;
  HandSim sim_;
  double residual_s_ = 0;
};

}  // namespace

std::unique_ptr<GripperBackend> make_sim_gripper(const plugin::Params& params, const HandParams& hand,
                                                 std::uint32_t slip_part, std::string& error) {
  sim::World world = sim::World::attach(params, error);
  if (!world.attached()) return nullptr;
  return std::make_unique<SimGripper>(std::move(world), hand, slip_part);
}

}  // namespace cellnet::hand
