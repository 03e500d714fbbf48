// The hand device (paper section 4.2): OPEN, CLOSE, GRASP [force], RELEASE (open on contact) for nets
// that command the gripper on its own (Fig. 4b). Its simulation backend grips the simulated world's parts
// where the arm device put the fingers. Signals: holding, slipping, dropped.
#include <cmath>
#include <string>
#include <utility>

#include "cellnet/hand/hand_sim.hpp"
#include "cellnet/hand/slip_fault.hpp"
#include "cellnet/plugin/device.hpp"
#include "cellnet/sim/world.hpp"

namespace {

constexpr double CONTROL_PERIOD_S = 0.001;  // the hand's servo rate

class HandDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    cellnet::hand::HandParams hand_params;
    std::uint32_t slip_part = 0;
    if (!cellnet::hand::read_hand_params(params, hand_params, error) ||
        !cellnet::hand::read_slip_part(params, slip_part, error)) {
      return false;
    }
    world_ = cellnet::sim::World::attach(params, error);
    if (!world_.attached()) return false;
    sim_.emplace(hand_params, slip_part);
    default_force_ = hand_params.max_force_n;
    return true;
  }

  cellnet_result start(const cellnet::plugin::Command& command) override {
    seq_ = command.seq;
    std::string refused;
    if (command.command == "OPEN") {
      refused = world_.update([&](cellnet::sim::WorldState& s) { return sim_->open(s); });
    } else if (command.command == "CLOSE") {
      sim_->close();
    } else if (command.command == "GRASP") {
      double force = default_force_;
      if (auto it = command.params.find("force"); it != command.params.end()) {
        const auto v = cellnet::plugin::parse_seconds(it->second);  // a number >= 0
        if (!v || *v <= 0) refused = "force must be a number of newtons above 0, not '" + it->second + "'";
        if (v) force = *v;
      }
      if (refused.empty()) sim_->grasp(force);
    } else if (command.command == "RELEASE") {
      refused = world_.update([&](cellnet::sim::WorldState& s) { return sim_->arm_release(s); });
    } else {
      refused = "the hand knows OPEN, CLOSE, GRASP and RELEASE, not '" + command.command + "'";
    }
    if (!refused.empty()) {
      seq_ = 0;
      host().log(2, "command " + command.command + " failed: " + refused);
      failed(command.seq, refused);
    }
    last_ = host().now();
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    if (!sim_ || (seq_ == 0 && !sim_->model().holding())) {
      last_ = now;
      return CELLNET_OK;
    }
    // Sub-step at the servo rate, so the result does not depend on how often the host calls.
    cellnet::hand::HandEvents events;
    world_.update([&](cellnet::sim::WorldState& s) {
      for (; last_ + CONTROL_PERIOD_S <= now; last_ += CONTROL_PERIOD_S) {
        const auto e = sim_->step(CONTROL_PERIOD_S, s);
        events.dropped = events.dropped ? events.dropped : e.dropped;
      }
    });
    const auto& model = sim_->model();
    host().signal("holding", model.holding() ? 1 : 0);
    host().signal("slipping", model.slip() > 0 ? 1 : 0);
    host().sample("slip", {model.slip(), model.force_n(), model.opening_mm()});
    if (events.dropped) {
      host().signal("dropped", events.dropped);
      if (seq_ != 0) failed(std::exchange(seq_, 0), "part " + std::to_string(events.dropped) + " slipped from the hand");
    }
    if (seq_ != 0 && model.settled()) {
      if (model.failure().empty()) {
        done(std::exchange(seq_, 0));
      } else {
        host().log(2, "command failed: " + model.failure());
        failed(std::exchange(seq_, 0), model.failure());
      }
    }
    return CELLNET_OK;
  }

  void stop() override {
    if (seq_ != 0) failed(std::exchange(seq_, 0), "stopped");
  }

 private:
  cellnet::sim::World world_;
  std::optional<cellnet::hand::HandSim> sim_;
  double default_force_ = 40;
  std::uint64_t seq_ = 0;
  double last_ = 0;
};

}  // namespace

CELLNET_REGISTER_DEVICE(HandDevice, "hand")
