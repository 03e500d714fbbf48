// SPDX-License-Identifier: Apache-2.0
// The arm device (paper section 4.2, Fig. 15): a 3-axis Cartesian arm with a wrist yaw, or a six-axis
// articulated arm (`model`, paper Fig. 16) behind the same task axes, and its hand. A
// command runs the place's sequence program with the place's position data; it is done when the last
// statement is, and fails (with FILE:LINE and why) on a bad program, a limit, a time-out, or a part that
// slips. The simulation backend acts on the simulated world: the hand takes parts from the station table
// and lets go of them only onto the mobile robot's tray.
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "cellnet/arm/arm_params.hpp"
#include "cellnet/arm/articulated_servo.hpp"
#include "cellnet/arm/motion_controller.hpp"
#include "cellnet/arm/program_runner.hpp"
#include "cellnet/arm/servo.hpp"
#include "cellnet/hand/hand_sim.hpp"
#include "cellnet/hand/slip_fault.hpp"
#include "cellnet/plugin/device.hpp"
#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/program.hpp"
#include "cellnet/sim/world.hpp"

namespace {

using cellnet::arm::AxisVector;

/// Longest stretch of cell clock the arm's physics replays after a stall, in seconds (500 Hz ticks: 30,000).
constexpr double MAX_CATCH_UP_S = 60.0;
/// Control periods one step() runs at most: a long catch-up is spread over several steps, so that the device's
/// thread comes back to beat its heartbeat (a step past 500 ms counts as a hung device).
constexpr int MAX_TICKS_PER_STEP = 250;
/// Wall time one step()'s catch-up runs at most: on a slow build (the sanitizers) on a loaded machine 250 control
/// periods of an articulated arm took seconds, and the device was lost as hung over and over. Well below the
/// heartbeat's hung limit, and long against the step period, so a device that needs the whole CPU to keep up
/// with the cell clock still gets nearly all of it (at 50 ms the sanitizer tree's carrying cell timed out).
constexpr auto MAX_STEP_WALL = std::chrono::milliseconds(400);

/// The arm's hand statements on the simulated hand, in the shared world.
class WorldHand final : public cellnet::arm::HandDriver {
 public:
  WorldHand(cellnet::sim::World& world, cellnet::hand::HandSim& sim) : world_(world), sim_(sim) {}
  std::string open() override {
    return world_.update([&](cellnet::sim::WorldState& s) { return sim_.open(s); });
  }
  void close() override { sim_.close(); }
  void grasp(double max_force_n) override { sim_.grasp(max_force_n); }
  std::string arm_release() override {
    return world_.update([&](cellnet::sim::WorldState& s) { return sim_.arm_release(s); });
  }
  [[nodiscard]] bool settled() const override { return sim_.model().settled(); }
  [[nodiscard]] std::string failure() const override { return sim_.model().failure(); }
  [[nodiscard]] bool holding() const override { return sim_.model().holding(); }
  [[nodiscard]] std::optional<std::pair<double, double>> proximity() const override {
    const auto object = sim_.object_between_fingers(world_.snapshot());
    const auto seen = sim_.model().sense(object);
    if (!seen.seen) return std::nullopt;
    return std::pair{seen.offset_mm, seen.angle_deg};
  }

 private:
  cellnet::sim::World& world_;
  cellnet::hand::HandSim& sim_;
};

class ArmDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  static std::span<const cellnet::plugin::ParamSpec> parameters() {
    static const auto table = cellnet::plugin::join_params(
        {cellnet::arm::arm_parameters(), cellnet::hand::hand_parameters(), cellnet::hand::slip_parameters()});
    return table;
  }

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    const auto values = cellnet::plugin::read_params(parameters(), params, error);
    if (!values || !cellnet::arm::read_arm_params(*values, params_, error)) return false;
    const cellnet::hand::HandParams hand_params = cellnet::hand::read_hand_params(*values);
    const std::uint32_t slip_part = cellnet::hand::read_slip_part(*values);
    world_ = cellnet::sim::World::attach(params, error);
    if (!world_.attached()) return false;
    if (params_.articulated) {
      auto servo = cellnet::arm::ArticulatedServo::make(*params_.articulated, params_.articulated->base, params_.home,
                                                        params_.servo, error);
      if (!servo) return false;
      articulated_ = servo.get();
      servo_ = std::move(servo);
    } else {
      servo_ = std::make_unique<cellnet::arm::SimServo>(params_.limits, params_.home, params_.servo);
    }
    motion_ = std::make_unique<cellnet::arm::MotionController>(*servo_, params_.limits, params_.motion);
    hand_sim_ = std::make_unique<cellnet::hand::HandSim>(hand_params, slip_part);
    hand_ = std::make_unique<WorldHand>(world_, *hand_sim_);
    return true;
  }

  cellnet_result start(const cellnet::plugin::Command& command) override {
    if (runner_ && seq_ != 0) failed(std::exchange(seq_, 0), "replaced by a new command");
    last_ = host().now();
    std::string why;
    auto runner = prepare(command, why);
    if (!runner) {
      fail_command(command.seq, why);
      return CELLNET_OK;
    }
    runner_ = std::move(runner);
    seq_ = command.seq;
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    if (!motion_) return CELLNET_OK;
    const double period = params_.motion.control_period_s;
    // A stalled process (a loaded machine) must not cost the arm its motion time: the cell clock and the
    // command's timeout ran on, so the physics catches up. Only a pause longer than any command's timeout (a
    // debugger) is dropped rather than replayed.
    if (now - last_ > MAX_CATCH_UP_S) last_ = now - MAX_CATCH_UP_S;
    const auto give_back = std::chrono::steady_clock::now() + MAX_STEP_WALL;
    for (int n = 0; n < MAX_TICKS_PER_STEP && last_ + period <= now; ++n, last_ += period) {
      tick(period);
      if (std::chrono::steady_clock::now() >= give_back) {
        last_ += period;  // this tick is done; the rest of the catch-up is the next step's
        break;
      }
    }
    report();
    sample_tool(now);
    return CELLNET_OK;
  }

  void stop() override {
    servo_->halt();
    if (runner_) runner_->abort("stopped");
    if (seq_ != 0) {
      sample_pose();
      failed(std::exchange(seq_, 0), "stopped");
    }
    runner_.reset();
  }

 private:
  // Parses the program and its position data and sets the on-line positions; nullptr with `why` set.
  std::unique_ptr<cellnet::arm::ProgramRunner> prepare(const cellnet::plugin::Command& command, std::string& why) {
    cellnet::robot::ProgramParse parse;
    if (!command.program.empty()) {
      parse = cellnet::robot::load_program(command.program);
    } else {
      // A place without a program names one statement: the command and its params (Fig. 4b).
      std::string text = command.command;
      for (const char* key : {"target", "via", "end", "distance", "force", "seconds", "percent"}) {
        if (auto it = command.params.find(key); it != command.params.end()) text += " " + it->second;
      }
      parse = cellnet::robot::parse_program(text, "command " + command.command + " of place " + command.place);
    }
    if (!parse.ok()) {
      why = one_line(cellnet::robot::format(parse.problems));
      return nullptr;
    }
    cellnet::robot::PositionTable positions;
    if (!command.positions.empty()) {
      auto loaded = cellnet::robot::load_positions(command.positions);
      if (!loaded.ok()) {
        why = one_line(cellnet::robot::format(loaded.problems));
        return nullptr;
      }
      positions = std::move(loaded.table);
    }
    bool needs_part = false;
    for (const auto& s : parse.program->statements) {
      for (const auto* term : cellnet::robot::referenced_positions(s)) needs_part = needs_part || term->name == "part";
    }
    if (needs_part && !positions.has("part") && !set_part(positions, why)) return nullptr;
    const auto missing = cellnet::robot::check_positions(*parse.program, positions, {"part"});
    if (!missing.empty()) {
      why = one_line(cellnet::robot::format(missing));
      return nullptr;
    }
    auto runner = std::make_unique<cellnet::arm::ProgramRunner>(*parse.program, std::move(positions), *motion_,
                                                                 *hand_, params_.default_force_n);
    if (const auto wrist = command.params.find("wrist"); wrist != command.params.end()) {
      if (wrist->second != "down") {
        why = "param wrist: only 'down' (the wrist keeps the tool pointing down), not '" + wrist->second + "'";
        return nullptr;
      }
      runner->keep_tool_down();
    }
    return runner;
  }

  // The on-line position `part`: the vision result [x_mm, y_mm, angle_deg, id] relative to the taught table.
  // The id is only a label: a real camera cannot know it and reports 0, and the pose alone says where to grasp
  // (whether there is a part at all is the vision device's parts_present, which the net gates the grasp on).
  bool set_part(cellnet::robot::PositionTable& positions, std::string& why) {
    double pose[4] = {0, 0, 0, 0};
    if (params_.part_source == cellnet::arm::PartSource::WORLD) {
      const auto state = world_.snapshot();
      bool found = false;
      for (std::uint32_t i = 0; i < state.part_count && !found; ++i) {
        const auto& p = state.parts[i];
        if (p.state != cellnet::sim::PartState::AT_STATION) continue;
        pose[0] = p.x_mm;
        pose[1] = p.y_mm;
        pose[2] = p.angle_deg;
        pose[3] = p.id;
        found = true;
      }
      if (!found) {
        why = "no part at the station (simulated vision sees none)";
        return false;
      }
    } else if (host().read(params_.part_variable, pose, 4) < 0) {
      why = "no shared variable '" + params_.part_variable +
            "' for the on-line position 'part' (the vision device writes it; in simulation `part_pose: world` "
            "stands in for vision)";
      return false;
    }
    std::string error;
    const auto table = positions.resolve("table", error);
    if (!table) {
      why = "the on-line position 'part' is relative to a taught frame 'table', and the position data has none";
      return false;
    }
    positions.set("part", *table * cellnet::robot::pose(pose[0], pose[1], 0, 0, 0, pose[2]));
    return true;
  }

  // The net sees failed:PLACE; the operator reads why in the log.
  void fail_command(std::uint64_t seq, const std::string& why) {
    host().log(2, "command " + std::to_string(seq) + " failed: " + why);
    failed(seq, why);
  }

  static std::string one_line(std::string text) {
    while (!text.empty() && text.back() == '\n') text.pop_back();
    for (auto& c : text) {
      if (c == '\n') c = ';';
    }
    return text;
  }

  void tick(double dt) {
    if (runner_) {
      const std::size_t statement = runner_->current();
      runner_->step(dt);
      // Where each statement of a running program ended, in the trace too: one step of a catch-up can hold a
      // stop at a position whole, and the samples of the steps alone would miss it.
      if (runner_->current() != statement && runner_->state() == cellnet::arm::RunState::RUNNING) sample_pose();
    }
    motion_->step(dt);
    const AxisVector q = motion_->pose();
    cellnet::hand::HandEvents events;
    world_.update([&](cellnet::sim::WorldState& s) {
      write_tool(s, q);
      events = hand_sim_->step(dt, s);
    });
    if (events.placed) ++loaded_;
    if (events.dropped) {
      dropped_part_ = events.dropped;
      if (runner_) runner_->abort("part " + std::to_string(events.dropped) + " slipped from the hand");
    }
    if (runner_ && runner_->state() != cellnet::arm::RunState::RUNNING) {
      // Where the command left the arm goes out before its end: whoever reads the pose once it ended (teach-in)
      // reads this one, not one from before it (a catch-up runs a whole motion within one step).
      sample_pose();
      if (runner_->state() == cellnet::arm::RunState::DONE) {
        done(std::exchange(seq_, 0));
      } else {
        fail_command(std::exchange(seq_, 0), runner_->failure());
      }
      runner_.reset();
    }
  }

  // The tool's pose and what lies below it, in the world's terms (the table's frame; the tray on the
  // mobile robot wherever the robot really is).
  [[nodiscard]] std::vector<double> tool_in_table(const AxisVector& q) const {
    const Eigen::Isometry3d tool = cellnet::robot::pose(q[0], q[1], q[2], 0, 0, q[3]);
    return cellnet::robot::pose_numbers(params_.sim_table.inverse() * tool);
  }

  void write_tool(cellnet::sim::WorldState& s, const AxisVector& q) const {
    const Eigen::Isometry3d tool = cellnet::robot::pose(q[0], q[1], q[2], 0, 0, q[3]);
    const auto numbers = tool_in_table(q);
    auto& hand = s.hand;
    hand.tool_known = 1;
    hand.tool_x_mm = numbers[0];
    hand.tool_y_mm = numbers[1];
    hand.tool_z_mm = numbers[2];
    hand.tool_yaw_deg = numbers[5];
    hand.up_acceleration_mm_s2 = motion_->z_acceleration();
    const Eigen::Isometry3d mobile = cellnet::robot::pose(s.mobile.x_mm, s.mobile.y_mm, 0, 0, 0, s.mobile.theta_rad * 180 / M_PI);
    const Eigen::Vector3d on_tray = (params_.sim_floor * mobile * Eigen::Translation3d(params_.sim_tray)).inverse() * tool.translation();
    if (std::abs(on_tray.x()) <= params_.tray_half_size_mm && std::abs(on_tray.y()) <= params_.tray_half_size_mm) {
      hand.surface_kind = 2;
      hand.surface_below_mm = on_tray.z();
    } else if (numbers[0] >= 0 && numbers[0] <= cellnet::sim::table_width_mm && numbers[1] >= 0 &&
               numbers[1] <= cellnet::sim::table_depth_mm) {
      hand.surface_kind = 1;
      hand.surface_below_mm = numbers[2];
    } else {
      hand.surface_kind = 0;
      hand.surface_below_mm = (params_.sim_floor.inverse() * tool.translation()).z();
    }
  }

  // Signals on change only: the net sees DEVICE.holding etc. without a flood of repeats.
  void report() {
    const auto& model = hand_sim_->model();
    emit("holding", model.holding() ? 1 : 0, holding_sent_);
    emit("slipping", model.slip() > 0 ? 1 : 0, slipping_sent_);
    emit("part_dropped", dropped_part_, dropped_sent_);
    if (loaded_ != loaded_sent_) {
      loaded_sent_ = loaded_;
      host().sample("summary.parts_loaded", {static_cast<double>(loaded_)});
    }
    sample_pose();
  }

  /// The tool's pose (x, y, z mm, yaw degrees) and, on an articulated arm, its joint angles (degrees). Every
  /// step, and ahead of a command's end status (samples and statuses reach the supervisor in the order sent).
  void sample_pose() {
    const AxisVector q = motion_->pose();
    host().sample("pose", {q[0], q[1], q[2], q[3]});
    if (articulated_) {
      const auto& j = articulated_->joints();
      host().sample("joints", {j[0], j[1], j[2], j[3], j[4], j[5]});
    }
  }

  /// The fingertips over the station table (x, y, z mm in the table's frame) for whoever draws the station (the
  /// live page): five times a second of cell time.
  void sample_tool(double now) {
    if (now < next_tool_sample_) return;
    next_tool_sample_ = now + 0.2;
    const auto at = tool_in_table(motion_->pose());
    host().sample("tool_on_table", {at[0], at[1], at[2]});
  }

  void emit(const char* name, double value, double& sent) {
    if (value == sent) return;
    sent = value;
    host().signal(name, value);
  }

  cellnet::arm::ArmParams params_;
  cellnet::sim::World world_;
  std::unique_ptr<cellnet::arm::ServoBackend> servo_;
  const cellnet::arm::ArticulatedServo* articulated_ = nullptr;  // servo_ when the arm is articulated
  std::unique_ptr<cellnet::arm::MotionController> motion_;
  std::unique_ptr<cellnet::hand::HandSim> hand_sim_;
  std::unique_ptr<WorldHand> hand_;
  std::unique_ptr<cellnet::arm::ProgramRunner> runner_;
  std::uint64_t seq_ = 0;
  double last_ = 0;
  double next_tool_sample_ = 0;
  std::uint32_t loaded_ = 0;
  std::uint32_t loaded_sent_ = 0;
  double dropped_part_ = 0;
  double holding_sent_ = -1;
  double slipping_sent_ = -1;
  double dropped_sent_ = -1;
};

}  // namespace

CELLNET_REGISTER_DEVICE(ArmDevice, "arm")
