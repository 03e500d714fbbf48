// SPDX-License-Identifier: Apache-2.0
// The hand device (paper section 4.2): OPEN, CLOSE, GRASP [force], RELEASE (open on contact) for nets
// that command the gripper on its own (Fig. 4b). It drives a GripperBackend: the simulation grips the
// simulated world's parts where the arm device put the fingers. Signals: holding, slipping, dropped.
#include <memory>
#include <span>
#include <string>
#include <utility>

#include "cellnet/hand/gripper_backend.hpp"
#include "cellnet/hand/hand_sim.hpp"
#include "cellnet/hand/slip_fault.hpp"
#include "cellnet/plugin/device.hpp"

namespace {

using cellnet::plugin::ParamSpec;

/// GRASP's parameter `force`, in N.
const ParamSpec FORCE{.name = "force", .type = cellnet::plugin::ParamType::NUMBER, .help = "N", .min = 0};

class HandDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  static std::span<const ParamSpec> parameters() {
    static const auto table = cellnet::plugin::join_params({cellnet::hand::hand_parameters(), cellnet::hand::slip_parameters()});
    return table;
  }

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    const auto values = cellnet::plugin::read_params(parameters(), params, error);
    if (!values) return false;
    const cellnet::hand::HandParams hand_params = cellnet::hand::read_hand_params(*values);
    if (const auto it = params.find("backend"); it != params.end() && it->second != "sim") {
      error = "backend `" + it->second + "`: no gripper driver is built in; implement cellnet::hand::GripperBackend "
              "(plugins/hand/include/cellnet/hand/gripper_backend.hpp) for your gripper's line";
      return false;
    }
    gripper_ = cellnet::hand::make_sim_gripper(params, hand_params, cellnet::hand::read_slip_part(*values), error);
    default_force_ = hand_params.max_force_n;
    return gripper_ != nullptr;
  }

  cellnet_result start(const cellnet::plugin::Command& command) override {
    seq_ = command.seq;
    std::string refused;
    if (command.command == "OPEN") {
      refused = gripper_->open();
    } else if (command.command == "CLOSE") {
      gripper_->close();
    } else if (command.command == "GRASP") {
      double force = default_force_;
      if (auto it = command.params.find("force"); it != command.params.end()) {
        const auto v = cellnet::plugin::parse_value(FORCE, it->first, it->second, refused);
        if (v && v->number <= 0) refused = "force must be a number of newtons above 0, not '" + it->second + "'";
        if (v) force = v->number;
      }
      if (refused.empty()) gripper_->grasp(force);
    } else if (command.command == "RELEASE") {
      refused = gripper_->arm_release();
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
    if (!gripper_ || (seq_ == 0 && !gripper_->needs_stepping())) {
      last_ = now;
      return CELLNET_OK;
    }
    const auto state = gripper_->step(now - last_);
    last_ = now;
    host().signal("holding", state.holding ? 1 : 0);
    host().signal("slipping", state.slip > 0 ? 1 : 0);
    host().sample("slip", {state.slip, state.force_n, state.opening_mm});
    if (state.dropped) {
      host().signal("dropped", state.dropped);
      if (seq_ != 0) failed(std::exchange(seq_, 0), "part " + std::to_string(state.dropped) + " slipped from the hand");
    }
    if (seq_ != 0 && state.settled) {
      if (state.failure.empty()) {
        done(std::exchange(seq_, 0));
      } else {
        host().log(2, "command failed: " + state.failure);
        failed(std::exchange(seq_, 0), state.failure);
      }
    }
    return CELLNET_OK;
  }

  void stop() override {
    if (seq_ != 0) failed(std::exchange(seq_, 0), "stopped");
  }

 private:
  std::unique_ptr<cellnet::hand::GripperBackend> gripper_;
  double default_force_ = 40;
  std::uint64_t seq_ = 0;
  double last_ = 0;
};

}  // namespace

CELLNET_REGISTER_DEVICE(HandDevice, "hand")
