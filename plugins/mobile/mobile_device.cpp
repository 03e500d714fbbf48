// SPDX-License-Identifier: Apache-2.0
// The mobile robot (paper section 4.3, Fig. 17) as two endpoints of one plugin, chosen by `role`:
//   trajectory (default): PLAN_ROUTE, WRITE_SUBGOAL, READ_LOCATION, MOVE_TO, UNLOAD, AVOID
//   tracking:             READ_SUBGOAL, TRACK, WRITE_LOCATION, TURN_IN_PLACE, AVOID
// The two share the current subgoal and location only through the net's shared variables, so the net's
// mutex places arbitrate between them; both drive the one robot whose true pose is in the simulated world.
// The robot steers by its own estimate of its pose (encoders, gyro, landmarks its camera recognises); the
// truth is only for its sensors and the tests.
// Each endpoint reaches the robot over its own RobotLink (a simulated radio in front of a simulated robot).
// Parameters are listed in plugins/README.md.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <utility>
#include <vector>

#include "cellnet/mobile/map_samples.hpp"
#include "cellnet/mobile/motion_client.hpp"
#include "cellnet/mobile/obstacle_mapping.hpp"
#include "cellnet/mobile/onboard_pose.hpp"
#include "cellnet/mobile/path_planner.hpp"
#include "cellnet/mobile/route_files.hpp"
#include "cellnet/mobile/simulated_radio.hpp"
#include "cellnet/plugin/device.hpp"
#include "cellnet/sim/world.hpp"

namespace {

using namespace cellnet::mobile;
using cellnet::plugin::Command;
using cellnet::plugin::Params;

using cellnet::plugin::ParamSpec;
using cellnet::plugin::ParamType;

/// TURN_IN_PLACE's parameter `angle_deg`.
const ParamSpec ANGLE{.name = "angle_deg", .type = ParamType::NUMBER, .help = "degrees to turn"};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

class MobileDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  static std::span<const ParamSpec> parameters() {
    static const ParamSpec table[] = {
        {.name = "role", .type = ParamType::CHOICE, .default_value = "trajectory",
         .help = "which controller of the robot this endpoint is", .choices = "trajectory|tracking"},
        {.name = "robot", .type = ParamType::INTEGER, .default_value = "0",
         .help = "which mobile robot of the cell this endpoint drives (its floor panel on the live page; the "
                 "simulated world has one: 0)", .min = 0, .max = 0},
        {.name = "map", .type = ParamType::PATH,
         .help = "the occupancy map file (lines `bounds X0 Y0 X1 Y1`, `obstacle X0 Y0 X1 Y1`; default: the built-in floor)"},
        {.name = "map.obstacles", .type = ParamType::STRING, .help = "X0,Y0,X1,Y1;... more obstacles on the map (mm)"},
        {.name = "fault.block_path", .type = ParamType::STRING,
         .help = "X0,Y0,X1,Y1;... obstacles on the floor that the map does not show (mm)"},
        {.name = "fault.radio_dropout", .type = ParamType::NUMBERS,
         .help = "START_S,DURATION_S: no radio message passes for a while (cell clock after activation)", .count = 2},
        {.name = "radio.latency_s", .type = ParamType::SECONDS, .default_value = "0.02",
         .help = "one-way delay of every radio message"},
        {.name = "radio.loss", .type = ParamType::NUMBER, .default_value = "0",
         .help = "probability that a radio message is lost, each way (below 1)", .min = 0, .max = 1},
        {.name = "radio.seed", .type = ParamType::INTEGER, .default_value = "1", .help = "seed of the radio's losses",
         .min = 0, .max = 4294967295.0},
        {.name = "radio.timeout_s", .type = ParamType::SECONDS, .default_value = "1",
         .help = "a radio request unanswered this long fails (above the latency)"},
        {.name = "goal_tolerance_mm", .type = ParamType::NUMBER, .default_value = "60",
         .help = "the robot is at its goal this close"},
        {.name = "unload_s", .type = ParamType::SECONDS, .default_value = "1", .help = "how long UNLOAD takes"},
        {.name = "avoid_s", .type = ParamType::SECONDS, .default_value = "0.5", .help = "how long AVOID takes"},
    };
    return table;
  }

  bool configure(const Params& params, std::string& error) override {
    const auto values = cellnet::plugin::read_params(parameters(), params, error);
    if (!values) return false;
    tracking_role_ = values->text("role") == "tracking";
    robot_ = static_cast<double>(values->integer("robot"));
    if (params.count("backend") && params.at("backend") == "real") {
      error = "backend `real`: no radio driver is built in; implement cellnet::mobile::RobotLink "
              "(plugins/mobile/include/cellnet/mobile/robot_link.hpp) for the robot's modem";
      return false;
    }
    OccupancyMap floor = OccupancyMap::default_floor();
    if (values->has("map")) {
      const std::string& path = values->text("map");
      if (!std::filesystem::exists(path)) {
        error = "map file '" + path + "' does not exist";
        return false;
      }
      if (!OccupancyMap::parse(read_text(path), path, floor, error)) return false;
    }
    std::vector<Rect> extra;
    if (values->has("map.obstacles") && !OccupancyMap::parse_rects(values->text("map.obstacles"), extra)) {
      error = "map.obstacles must be X0,Y0,X1,Y1;... with X0 < X1 and Y0 < Y1, not '" + values->text("map.obstacles") + "'";
      return false;
    }
    for (const auto& r : extra) floor.add_obstacle(r);
    known_ = std::make_unique<OccupancyMap>(floor);
    // A blocked path: obstacles that are on the floor but not on the map the planner was given.
    if (values->has("fault.block_path")) {
      std::vector<Rect> blocks;
      if (!OccupancyMap::parse_rects(values->text("fault.block_path"), blocks) || blocks.empty()) {
        error = "fault.block_path must be X0,Y0,X1,Y1;... (mm), not '" + values->text("fault.block_path") + "'";
        return false;
      }
      for (const auto& r : blocks) floor.add_obstacle(r);
    }
    RadioParams radio;
    radio.latency_s = values->number("radio.latency_s");
    radio.loss = values->number("radio.loss");
    link_timeout_s_ = values->number("radio.timeout_s");
    if (radio.loss >= 1 || link_timeout_s_ <= radio.latency_s) {
      error = "radio needs 0 <= radio.loss < 1, radio.latency_s >= 0 and radio.timeout_s above the latency";
      return false;
    }
    // The two endpoints have radios of their own: different seeds, so they do not lose the same messages.
    radio.seed = static_cast<std::uint32_t>(values->integer("radio.seed")) + (tracking_role_ ? 7919U : 0U);
    if (values->has("fault.radio_dropout")) {
      const auto& dropout = values->numbers("fault.radio_dropout");
      dropout_at_ = dropout[0];
      radio.dropout_s = dropout[1];
      if (dropout_at_ < 0 || radio.dropout_s <= 0) {
        error = "fault.radio_dropout must be START_S,DURATION_S (cell clock after activation), not '" +
                values->text("fault.radio_dropout") + "'";
        return false;
      }
    }
    radio_ = radio;
    // The landmarks are the world's (the cell file's `world.landmarks`), so every endpoint knows the same.
    sensing_.landmarks = default_landmarks();
    if (const auto it = params.find("world.landmarks"); it != params.end() &&
                                                         !parse_landmarks(it->second, sensing_.landmarks, error)) {
      error = "world.landmarks: " + error;
      return false;
    }
    // Every endpoint simulates the one robot's sensors: the same seed, so they agree on its gyro's drift.
    if (const auto it = params.find("world.seed"); it != params.end()) {
      sensing_.seed = static_cast<std::uint32_t>(std::strtoul(it->second.c_str(), nullptr, 10));
    }
    goal_tolerance_mm_ = values->number("goal_tolerance_mm");
    unload_s_ = values->number("unload_s");
    avoid_s_ = values->number("avoid_s");
    floor_ = std::make_unique<OccupancyMap>(floor);
    world_ = cellnet::sim::World::attach(params, error);
    return world_.attached();
  }

  cellnet_result activate() override {
    const double now = host().now();
    RadioParams radio = radio_;
    if (radio.dropout_s > 0) radio.dropout_start_s = now + dropout_at_;
    auto robot = [this](const std::function<void(RobotState&)>& change) {
      world_.update([&](cellnet::sim::WorldState& s) {
        RobotState r = robot_state(s);
        change(r);
        s.mobile = cellnet::sim::FloorPose{r.truth.x, r.truth.y, r.truth.theta};
        s.mobile_estimate.valid = r.estimate.valid ? 1 : 0;
        std::copy(std::begin(r.estimate.state), std::end(r.estimate.state), s.mobile_estimate.state);
        std::copy(std::begin(r.estimate.covariance), std::end(r.estimate.covariance), s.mobile_estimate.covariance);
      });
    };
    link_ = std::make_unique<SimulatedRadioLink>(radio, SimulatedRobot(*floor_, {}, {}, sensing_), robot);
    motion_ = std::make_unique<MotionClient>(*link_, link_timeout_s_);
    return CELLNET_OK;
  }

  cellnet_result start(const Command& c) override {
    const double now = host().now();
    const std::string& cmd = c.command;
    if (cmd == "AVOID") {
      timed_.push_back(Timed{c.seq, now + avoid_s_, cmd});
      return CELLNET_OK;
    }
    if (tracking_role_) {
      if (cmd == "READ_SUBGOAL") return read_subgoal(c);
      if (cmd == "TRACK") return start_motion(c, MotionKind::TRACK, now);
      if (cmd == "WRITE_LOCATION") return write_location(c);
      if (cmd == "TURN_IN_PLACE") return start_motion(c, MotionKind::TURN, now);
    } else {
      if (cmd == "PLAN_ROUTE") return plan_route(c);
      if (cmd == "WRITE_SUBGOAL") return write_subgoal(c);
      if (cmd == "READ_LOCATION") return read_location(c);
      if (cmd == "MOVE_TO") return move_to(c, now);
      if (cmd == "UNLOAD") {
        timed_.push_back(Timed{c.seq, now + unload_s_, cmd});
        return CELLNET_OK;
      }
    }
    failed(c.seq, "the " + std::string(tracking_role_ ? "tracking" : "trajectory") + " controller has no command '" + cmd + "'");
    return CELLNET_OK;
  }

  cellnet_result step(double now) override {
    const MotionOutcome outcome = motion_->poll(now);
    const bool up = motion_->link_up(now) || !motion_->last_report();
    if (up != link_was_up_) {
      link_was_up_ = up;
      host().signal("link_lost", up ? 0 : 1);
    }
    sample_estimate(now);
    sample_map(now);
    if (motion_seq_ != 0) follow_motion(outcome, now);
    for (auto it = timed_.begin(); it != timed_.end();) {
      if (now < it->due) {
        ++it;
        continue;
      }
      const Timed t = *it;
      it = timed_.erase(it);
      if (t.command == "AVOID") {
        avoid(t.seq);
      } else {
        unload(t.seq);
      }
    }
    return CELLNET_OK;
  }

  /// Stops the robot: the motion under way fails. Sensing passes (AVOID) and the unloading go on: they do
  /// not move the robot, and failing them would leave the net an alarm it does not handle.
  void stop() override {
    if (motion_) motion_->hold(host().now());
    if (motion_seq_ != 0) failed(std::exchange(motion_seq_, 0), "stopped");
  }

 private:
  enum class MotionKind { TRACK, TURN, MOVE_TO };
  struct Timed {
    std::uint64_t seq;
    double due;
    std::string command;
  };

  static RobotState robot_state(const cellnet::sim::WorldState& s) {
    RobotState r;
    r.truth = Pose{s.mobile.x_mm, s.mobile.y_mm, s.mobile.theta_rad};
    r.estimate.valid = s.mobile_estimate.valid != 0;
    std::copy(std::begin(s.mobile_estimate.state), std::end(s.mobile_estimate.state), r.estimate.state);
    std::copy(std::begin(s.mobile_estimate.covariance), std::end(s.mobile_estimate.covariance),
              r.estimate.covariance);
    return r;
  }

  /// Where the robot says it is: its last report, or before any its estimate as it stands (a robot that has
  /// not moved yet knows where it was put).
  [[nodiscard]] Pose sensed_pose() const {
    if (const auto& r = motion_->last_report()) return r->pose;
    const RobotState r = robot_state(world_.snapshot());
    return OnBoardPose::believed(r.estimate, r.truth);
  }

  /// The estimate and its uncertainty as trace samples, twice a second of cell time while this endpoint moves
  /// the robot.
  void sample_estimate(double now) {
    const auto& r = motion_->last_report();
    if (!r || motion_seq_ == 0 || now < next_estimate_sample_) return;
    next_estimate_sample_ = now + 0.5;
    host().sample("pose_estimate", {r->pose.x, r->pose.y, r->pose.theta});
    host().sample("pose_uncertainty", {r->position_sigma_mm, r->heading_sigma_rad});
  }

  /// Which robot this endpoint drives (`robot`), once; and for a trajectory controller the map it plans on
  /// (MapSamples: on change, bounded).
  void sample_map(double now) {
    if (!robot_sampled_) host().sample("robot", {robot_});
    robot_sampled_ = true;
    if (tracking_role_) return;
    for (const auto& s : map_samples_.due(*known_, now)) host().sample(s.name, s.values);
  }

  /// Puts what the infrared sensors report into the map the trajectory controller plans on.
  int map_obstacles() {
    const auto& report = motion_->last_report();
    return report ? map_seen_obstacles(*known_, *report) : 0;
  }

  bool replan(Point goal) {
    const Pose at = sensed_pose();
    route_ = PathPlanner(*known_, PlannerClearance{}).plan(Point{at.x, at.y}, goal);
    next_ = 0;
    sample_route();
    return !route_.empty();
  }

  /// The planned path for whoever draws the world (the live page): `route` {subgoals, goal x, goal y}, then
  /// one `route_point` {x, y, index} per subgoal, at most MAX_ROUTE_SAMPLES of them (a plan is pulled taut into
  /// a few), once per plan.
  void sample_route() {
    static constexpr std::size_t MAX_ROUTE_SAMPLES = 64;
    host().sample("route", {static_cast<double>(route_.size()), goal_.x, goal_.y});
    for (std::size_t i = 0; i < route_.size() && i < MAX_ROUTE_SAMPLES; ++i) {
      host().sample("route_point", {route_[i].x, route_[i].y, static_cast<double>(i)});
    }
  }

  /// The subgoal the robot is on its way to now: `subgoal` {x, y, index}, when it changes.
  void sample_subgoal() {
    if (next_ >= route_.size()) return;
    host().sample("subgoal", {route_[next_].x, route_[next_].y, static_cast<double>(next_)});
  }

  bool load_goal(const Command& c, Point& goal) {
    RouteProgram program;
    std::map<std::string, Pose> positions;
    std::string error;
    if (!read_route_program(c.program, program, error) || !read_positions(c.positions, positions, error)) {
      failed(c.seq, error);
      return false;
    }
    const auto it = positions.find(program.goal);
    if (it == positions.end()) {
      failed(c.seq, c.positions + ": no position named '" + program.goal + "' (the goal of " + c.program + ")");
      return false;
    }
    goal = Point{it->second.x, it->second.y};
    return true;
  }

  cellnet_result plan_route(const Command& c) {
    host().signal("at_goal", 0);
    if (!load_goal(c, goal_)) return CELLNET_OK;
    written_ = false;
    if (!replan(goal_)) {
      failed(c.seq, "no path to the goal on the map");
      return CELLNET_OK;
    }
    host().log(0, "route planned: " + std::to_string(route_.size()) + " subgoals");
    done(c.seq);
    return CELLNET_OK;
  }

  cellnet_result write_subgoal(const Command& c) {
    // The last subgoal handed over was never reached: the tracking controller was blocked. Map what the
    // sensors see now and plan around it (the trajectory controller modifies the subgoals).
    if (written_ || next_ >= route_.size()) {
      const int marked = map_obstacles();
      if (!replan(goal_)) {
        failed(c.seq, "no way past the obstacle to the goal");
        return CELLNET_OK;
      }
      host().log(1, "subgoals modified after a blockage (" + std::to_string(marked) + " map cells marked): " +
                        std::to_string(route_.size()) + " subgoals");
    }
    const double value[2] = {route_[next_].x, route_[next_].y};
    if (!host().write("subgoal", value, 2)) {
      failed(c.seq, "write of `subgoal` refused (this endpoint does not hold its mutex place)");
      return CELLNET_OK;
    }
    written_ = true;
    sample_subgoal();
    done(c.seq);
    return CELLNET_OK;
  }

  cellnet_result read_location(const Command& c) {
    double location[3] = {0, 0, 0};
    if (host().read("location", location, 3) < 0) {
      failed(c.seq, "the net declares no shared variable `location`");
      return CELLNET_OK;
    }
    map_obstacles();
    if (c.params.count("purpose") && c.params.at("purpose") == "map") {
      done(c.seq);
      return CELLNET_OK;
    }
    const Point at{location[0], location[1]};
    if (written_ && next_ < route_.size() && distance(at, route_[next_]) <= 2 * goal_tolerance_mm_) {
      ++next_;
      written_ = false;
    }
    // The pose sensing's verdict, a gate of the net: raised before the command ends, so the net sees it.
    host().signal("at_goal", distance(at, goal_) <= goal_tolerance_mm_ ? 1 : 0);
    done(c.seq);
    return CELLNET_OK;
  }

  cellnet_result read_subgoal(const Command& c) {
    double value[2] = {0, 0};
    if (host().read("subgoal", value, 2) < 0) {
      failed(c.seq, "the net declares no shared variable `subgoal`");
      return CELLNET_OK;
    }
    target_ = Point{value[0], value[1]};
    done(c.seq);
    return CELLNET_OK;
  }

  cellnet_result write_location(const Command& c) {
    const Pose at = sensed_pose();
    const double value[3] = {at.x, at.y, at.theta};
    if (!host().write("location", value, 3)) {
      failed(c.seq, "write of `location` refused (this endpoint does not hold its mutex place)");
      return CELLNET_OK;
    }
    done(c.seq);
    return CELLNET_OK;
  }

  cellnet_result move_to(const Command& c, double now) {
    if (!load_goal(c, goal_)) return CELLNET_OK;
    // Already there (the task ended before the robot left home): nothing to plan, and no route of one point.
    if (const Pose at = sensed_pose(); distance(Point{at.x, at.y}, goal_) <= goal_tolerance_mm_) {
      done(c.seq);
      return CELLNET_OK;
    }
    if (!replan(goal_)) {
      failed(c.seq, "no path to the goal on the map");
      return CELLNET_OK;
    }
    replans_ = 0;
    return start_motion(c, MotionKind::MOVE_TO, now);
  }

  /// The turn that looks freest: towards the side whose infrared sensors see farther.
  [[nodiscard]] double free_turn(double magnitude) const {
    const auto& r = motion_->last_report();
    if (!r) return magnitude;
    const double right = r->infrared_mm[0] + r->infrared_mm[1];
    const double left = r->infrared_mm[3] + r->infrared_mm[4];
    return left >= right ? magnitude : -magnitude;
  }

  cellnet_result start_motion(const Command& c, MotionKind kind, double now) {
    if (motion_seq_ != 0) failed(std::exchange(motion_seq_, 0), "replaced by a new motion");
    motion_seq_ = c.seq;
    motion_kind_ = kind;
    Setpoint sp;
    if (kind == MotionKind::TURN) {
      double degrees = 90;
      if (const auto it = c.params.find("angle_deg"); it != c.params.end()) {
        std::string why;
        const auto angle = cellnet::plugin::parse_value(ANGLE, it->first, it->second, why);
        if (!angle) {
          failed(std::exchange(motion_seq_, 0), why);
          return CELLNET_OK;
        }
        degrees = angle->number;
      }
      turning_ = true;
      sp.mode = MotionMode::TURN;
      sp.turn_rad = free_turn(degrees * std::numbers::pi / 180);
    } else {
      turning_ = false;
      sp.mode = MotionMode::TRACK;
      sp.target = kind == MotionKind::TRACK ? target_ : route_[next_];
      sp.tolerance_mm = goal_tolerance_mm_ / 2;
      if (kind == MotionKind::MOVE_TO) sample_subgoal();
    }
    motion_->start(sp, now);
    return CELLNET_OK;
  }

  void follow_motion(MotionOutcome outcome, double now) {
    switch (outcome) {
      case MotionOutcome::LINK_LOST:
        motion_->hold(now);
        failed(std::exchange(motion_seq_, 0), "radio link lost: no report from the robot for " +
                                                  std::to_string(link_timeout_s_) + " s");
        return;
      case MotionOutcome::REACHED:
        if (motion_kind_ == MotionKind::MOVE_TO && (turning_ || next_ + 1 < route_.size())) {
          if (!turning_) ++next_;
          continue_route(now);
          return;
        }
        done(std::exchange(motion_seq_, 0));
        return;
      case MotionOutcome::BLOCKED:
      case MotionOutcome::NO_PROGRESS: {
        const std::string why = outcome == MotionOutcome::BLOCKED ? blocked_reason() : "no progress";
        if (motion_kind_ != MotionKind::MOVE_TO) {
          failed(std::exchange(motion_seq_, 0), why);
          return;
        }
        // On a route of its own the trajectory controller handles the blockage itself: map the obstacle,
        // turn in place, plan again.
        if (++replans_ > 8) {
          failed(std::exchange(motion_seq_, 0), why + ", and no way past after 8 tries");
          return;
        }
        map_obstacles();
        Setpoint turn;
        turn.mode = MotionMode::TURN;
        turn.turn_rad = free_turn(std::numbers::pi / 2);
        turning_ = true;
        motion_->start(turn, now);
        return;
      }
      default:
        return;
    }
  }

  /// Which of the robot's sensors saw the blockage.
  [[nodiscard]] std::string blocked_reason() const {
    const auto& r = motion_->last_report();
    if (!r) return "path blocked: obstacle ahead";
    const double infrared = std::min({r->infrared_mm[1], r->infrared_mm[2], r->infrared_mm[3]});
    return "path blocked: obstacle ahead (camera: clear for " + std::to_string(static_cast<int>(r->camera_clear_mm)) +
           " mm, infrared: " + std::to_string(static_cast<int>(infrared)) + " mm)";
  }

  void continue_route(double now) {
    if (turning_) {
      turning_ = false;
      if (!replan(goal_)) {
        failed(std::exchange(motion_seq_, 0), "no way past the obstacle to the goal");
        return;
      }
    }
    Setpoint sp;
    sp.mode = MotionMode::TRACK;
    sp.target = route_[next_];
    sp.tolerance_mm = goal_tolerance_mm_ / 2;
    sample_subgoal();
    motion_->start(sp, now);
  }

  void avoid(std::uint64_t seq) {
    // One pass of obstacle avoidance: read the infrared ranges, map what is new, tell the net if close.
    const auto& r = motion_->last_report();
    double nearest = TrackingParams{}.infrared_range_mm;
    if (r) nearest = *std::min_element(std::begin(r->infrared_mm), std::end(r->infrared_mm));
    if (!tracking_role_) map_obstacles();
    host().sample("infrared_min_mm", {nearest});
    if (r) host().sample("camera_clear_mm", {r->camera_clear_mm});
    host().signal("obstacle_near", nearest < TrackingParams{}.slow_distance_mm ? 1 : 0);
    done(seq);
  }

  void unload(std::uint64_t seq) {
    const auto delivered = world_.update([](cellnet::sim::WorldState& s) -> std::int64_t {
      for (std::uint32_t i = 0; i < s.part_count; ++i) {
        if (s.parts[i].state == cellnet::sim::PartState::ON_MOBILE) {
          s.parts[i].state = cellnet::sim::PartState::DELIVERED;
          return ++s.delivered;
        }
      }
      return -1;
    });
    if (delivered < 0) {
      failed(seq, "no part on the tray to unload");
      return;
    }
    host().sample("summary.parts_delivered", {static_cast<double>(delivered)});
    host().log(1, "part unloaded at the depository (" + std::to_string(delivered) + " delivered)");
    done(seq);
  }

  bool tracking_role_ = false;
  double robot_ = 0;
  bool robot_sampled_ = false;
  MapSamples map_samples_;
  RadioParams radio_;
  double dropout_at_ = 0;
  double link_timeout_s_ = 1.0;
  double goal_tolerance_mm_ = 60;
  double unload_s_ = 1.0;
  double avoid_s_ = 0.5;
  std::unique_ptr<OccupancyMap> floor_;  ///< the true floor (with faults), which the sensors see
  std::unique_ptr<OccupancyMap> known_;  ///< what the trajectory controller knows and plans on
  cellnet::sim::World world_;
  std::unique_ptr<SimulatedRadioLink> link_;
  std::unique_ptr<MotionClient> motion_;
  bool link_was_up_ = true;
  PoseSensing sensing_;
  double next_estimate_sample_ = 0;
  // Trajectory controller.
  Point goal_;
  std::vector<Point> route_;
  std::size_t next_ = 0;
  bool written_ = false;  ///< a subgoal was handed over and not yet seen reached
  int replans_ = 0;
  // Tracking controller.
  Point target_;
  // The one motion under way.
  std::uint64_t motion_seq_ = 0;
  MotionKind motion_kind_ = MotionKind::TRACK;
  bool turning_ = false;
  std::vector<Timed> timed_;
};

}  // namespace

CELLNET_REGISTER_DEVICE(MobileDevice, "mobile")
