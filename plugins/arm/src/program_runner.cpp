// SPDX-License-Identifier: Apache-2.0
// The interpreter of sequence programs: one statement at a time, each a small state machine polled at
// the control rate.
#include "cellnet/arm/program_runner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cellnet::arm {

using robot::Op;

namespace {
constexpr double RELEASE_SPEED = 0.1;  // RELEASE feels for contact slowly
constexpr double ALIGN_MM = 0.3;       // GRASP corrects the tool when the proximity arrays see it off by more
constexpr double ALIGN_DEG = 0.5;

bool is_motion(Op op) {
  return op == Op::MOVE || op == Op::MOVES || op == Op::MOVEC || op == Op::APPRO || op == Op::APPROS ||
         op == Op::DEPART || op == Op::DEPARTS;
}
}  // namespace

AxisVector to_axes(const Eigen::Isometry3d& pose, double near_yaw) {
  const Eigen::Matrix3d r = pose.rotation();
  double yaw = std::atan2(r(1, 0), r(0, 0)) * 180.0 / M_PI;
  yaw += 360.0 * std::round((near_yaw - yaw) / 360.0);
  const Eigen::Vector3d p = pose.translation();
  return {p.x(), p.y(), p.z(), yaw};
}

ProgramRunner::ProgramRunner(robot::Program program, robot::PositionTable positions, MotionController& motion,
                             HandDriver& hand, double default_force_n)
    : program_(std::move(program)),
      positions_(std::move(positions)),
      motion_(motion),
      hand_(hand),
      default_force_n_(default_force_n),
      reference_(motion.setpoint().position) {
  if (program_.statements.empty()) state_ = RunState::DONE;
  if (const JointSpace* space = motion_.joint_space()) {
    // Precision points become poses through the arm's own kinematics, so every statement can name them.
    positions_.set_joints_to_pose([space](const std::vector<double>& angles, std::string& error) {
      std::optional<Eigen::Isometry3d> pose;
      if (angles.size() != joint_count) {
        error = "the arm has " + std::to_string(joint_count) + " joints, the position " + std::to_string(angles.size());
        return pose;
      }
      JointVector q{};
      std::copy(angles.begin(), angles.end(), q.begin());
      pose = space->pose_at(q);
      return pose;
    });
  }
}

void ProgramRunner::fail(const std::string& why) {
  if (state_ != RunState::RUNNING) return;
  state_ = RunState::FAILED;
  const auto& s = program_.statements[std::min(index_, program_.statements.size() - 1)];
  failure_ = program_.file + ":" + std::to_string(s.line) + ": " + robot::keyword(s.op) + ": " + why;
}

void ProgramRunner::abort(const std::string& why) { fail(why); }

bool ProgramRunner::next_is_motion() const {
  return index_ + 1 < program_.statements.size() && is_motion(program_.statements[index_ + 1].op);
}

bool ProgramRunner::resolve(const robot::Term& term, AxisVector& out) {
  std::string error;
  const auto pose = positions_.resolve(term, error);
  if (!pose) {
    fail(error);
    return false;
  }
  out = to_axes(*pose, reference_[3]);
  return true;
}

bool ProgramRunner::start_motion(const Segment& segment) {
  const std::string refused = motion_.start(segment, continue_ && next_is_motion());
  if (!refused.empty()) {
    fail(refused);
    return false;
  }
  reference_ = segment.end();
  return true;
}

bool ProgramRunner::start_free_motion(const AxisVector& target) {
  const JointSpace* space = motion_.joint_space();
  if (space == nullptr) return start_motion(Segment::point_to_point(reference_, target, motion_.limits(), speed_));
  std::string error;
  const auto to = space->joints_at(target, error);
  if (!to) {
    std::ostringstream out;
    out << "target (" << target[0] << ", " << target[1] << ", " << target[2] << ", " << target[3] << ") is " << error;
    fail(out.str());
    return false;
  }
  return start_joint_motion(*to);
}

const JointVector* ProgramRunner::precision_point(const robot::Term& term) {
  const JointSpace* space = motion_.joint_space();
  const robot::JointPosition* point = term.literal.empty() && !term.inverse ? positions_.joints(term.name) : nullptr;
  if (space == nullptr || point == nullptr || point->angles_deg.size() != joint_count) return nullptr;
  std::copy(point->angles_deg.begin(), point->angles_deg.end(), precision_target_.begin());
  if (keep_tool_down_ && !tool_down(*space, term.name)) return nullptr;
  // Joint angles as given: the arm turns to exactly these, so they must be ones it can follow to.
  if (std::string why = space->check_joints(precision_target_); !why.empty()) {
    fail("precision point '" + term.name + "': " + why);
    return nullptr;
  }
  return &precision_target_;
}

bool ProgramRunner::tool_down(const JointSpace& space, const std::string& name) {
  std::string error;
  const auto down = space.with_tool_down(precision_target_, error);
  const auto present = down ? space.joints_at(reference_, error) : std::nullopt;
  if (!present) {
    fail("precision point '" + name + "': " + error);
    return false;
  }
  // The wrist undoing the very turn asked for (joint 4 or 5 alone tilts the tool) moves nothing: say so. The
  // present joints come from the reference pose, which a settling arm is a few thousandths of a degree from,
  // so "undone" is judged against the size of the turn, not against zero.
  std::size_t asked = 0;
  double change = 0;
  for (std::size_t i = 0; i < joint_count; ++i) {
    const double turn = std::abs(precision_target_[i] - (*present)[i]);
    if (turn > change) {
      change = turn;
      asked = i;
    }
  }
  if (change > 1e-3 && std::abs((*down)[asked] - (*present)[asked]) < 0.1 * change) {
    fail("precision point '" + name + "': joint " + std::to_string(asked + 1) +
         " cannot turn on its own while the wrist keeps the tool pointing down");
    return false;
  }
  precision_target_ = *down;
  return true;
}

bool ProgramRunner::start_joint_motion(const JointVector& to) {
  const JointSpace& space = *motion_.joint_space();
  std::string error;
  const auto from = space.joints_at(reference_, error);
  if (!from) {
    fail("the arm's joints at the start cannot be found: " + error);
    return false;
  }
  return start_motion(Segment::joint_interpolated(space, *from, to, reference_[3], speed_));
}

void ProgramRunner::step(double dt) {
  if (state_ != RunState::RUNNING) return;
  // Statements that take no time run back to back within one step.
  while (state_ == RunState::RUNNING) {
    if (index_ >= program_.statements.size()) {
      state_ = RunState::DONE;
      return;
    }
    const auto& s = program_.statements[index_];
    if (!active_) {
      phase_ = 0;
      timer_ = 0;
      if (!begin(s)) return;
      active_ = true;
    }
    if (!poll(s, dt)) return;  // still running
    active_ = false;
    ++index_;
    dt = 0;
  }
}

bool ProgramRunner::begin(const robot::Statement& s) {
  const auto& limits = motion_.limits();
  AxisVector target{};
  switch (s.op) {
    case Op::MOVE:
      if (const JointVector* joints = precision_point(s.positions[0])) return start_joint_motion(*joints);
      return state_ == RunState::RUNNING && resolve(s.positions[0], target) && start_free_motion(target);
    case Op::MOVES:
      return resolve(s.positions[0], target) && start_motion(Segment::straight(reference_, target, limits, speed_));
    case Op::APPRO:
    case Op::APPROS: {
      std::string error;
      const auto pose = positions_.resolve(s.positions[0], error);
      if (!pose) {
        fail(error);
        return false;
      }
      // Above the position along its own z axis (up, for positions taught with the tool pointing down).
      target = to_axes(*pose * Eigen::Translation3d(0, 0, *s.number), reference_[3]);
      return s.op == Op::APPRO ? start_free_motion(target)
                               : start_motion(Segment::straight(reference_, target, limits, speed_));
    }
    case Op::DEPART:
    case Op::DEPARTS:
      target = reference_;
      target[2] += *s.number;  // back along the tool's axis, which this arm keeps vertical
      return s.op == Op::DEPART ? start_free_motion(target)
                                : start_motion(Segment::straight(reference_, target, limits, speed_));
    case Op::MOVEC: {
      AxisVector via{};
      if (!resolve(s.positions[0], via) || !resolve(s.positions[1], target)) return false;
      Segment arc;
      if (!Segment::circular(reference_, via, target, s.orientation == robot::ArcOrientation::CENTRE, limits, speed_,
                             arc)) {
        fail("the start, '" + s.positions[0].name + "' and '" + s.positions[1].name + "' lie on one line: no circle");
        return false;
      }
      return start_motion(arc);
    }
    case Op::OPEN: {
      const std::string refused = hand_.open();
      if (!refused.empty()) fail(refused);
      return refused.empty();
    }
    case Op::CLOSE:
      hand_.close();
      return true;
    case Op::GRASP:
      return true;  // phases in poll(): align on the proximity arrays, then close and raise the force
    case Op::RELEASE: {
      const std::string refused = hand_.arm_release();
      if (!refused.empty()) {
        fail(refused);
        return false;
      }
      target = reference_;
      target[2] -= s.number.value_or(50);
      const std::string motion_refused =
          motion_.start(Segment::straight(reference_, target, limits, std::min(speed_, RELEASE_SPEED)), false);
      if (!motion_refused.empty()) fail(motion_refused);
      return motion_refused.empty();
    }
    case Op::FRAME: {
      std::string error;
      const auto frame = positions_.evaluate(s.frame, error);
      if (!frame) {
        fail(error);
        return false;
      }
      positions_.set(s.frame_name, *frame);
      return true;
    }
    case Op::SPEED:
      speed_ = *s.number / 100.0;
      return true;
    case Op::DELAY:
    case Op::CONTINUE:
    case Op::STOP:
      if (s.op == Op::CONTINUE) continue_ = true;
      if (s.op == Op::STOP) continue_ = false;
      return true;
  }
  return true;
}

bool ProgramRunner::poll(const robot::Statement& s, double dt) {
  switch (s.op) {
    case Op::MOVE:
    case Op::MOVES:
    case Op::MOVEC:
    case Op::APPRO:
    case Op::APPROS:
    case Op::DEPART:
    case Op::DEPARTS:
      if (motion_.state() == MotionState::FAILED) fail(motion_.failure());
      return motion_.state() == MotionState::DONE;
    case Op::OPEN:
    case Op::CLOSE:
      if (!hand_.settled()) return false;
      if (!hand_.failure().empty()) fail(hand_.failure());
      return state_ == RunState::RUNNING;
    case Op::GRASP:
      if (phase_ == 0) {
        // The proximity arrays see the part: turn and shift the tool onto it before closing (section 4.2:
        // "grasp a workpiece in an appropriate direction").
        phase_ = 2;
        if (const auto seen = hand_.proximity();
            seen && (std::abs(seen->first) > ALIGN_MM || std::abs(seen->second) > ALIGN_DEG)) {
          const double yaw = reference_[3] * M_PI / 180.0;
          AxisVector target = reference_;
          target[0] += -std::sin(yaw) * seen->first;
          target[1] += std::cos(yaw) * seen->first;
          target[3] += seen->second;
          const bool was_continuing = continue_;
          continue_ = false;
          const bool started = start_motion(Segment::straight(reference_, target, motion_.limits(), speed_));
          continue_ = was_continuing;
          if (!started) return false;
          phase_ = 1;
        }
      }
      if (phase_ == 1) {
        if (motion_.state() == MotionState::FAILED) fail(motion_.failure());
        if (motion_.state() != MotionState::DONE) return false;
        phase_ = 2;
      }
      if (phase_ == 2) {
        hand_.grasp(s.number.value_or(default_force_n_));
        phase_ = 3;
        return false;
      }
      if (!hand_.settled()) return false;
      if (!hand_.failure().empty()) fail(hand_.failure());
      return state_ == RunState::RUNNING;
    case Op::RELEASE:
      if (!hand_.holding()) {
        if (phase_ == 0) {
          motion_.hold();  // contact: stop going down where the part was let go
          reference_ = motion_.setpoint().position;
          phase_ = 1;
        }
        return hand_.settled();
      }
      if (motion_.state() == MotionState::FAILED) {
        fail(motion_.failure());
      } else if (motion_.state() == MotionState::DONE) {
        fail("no contact within " + std::to_string(s.number.value_or(50)) + " mm below the start: nothing to release onto");
      }
      return false;
    case Op::DELAY:
      timer_ += dt;
      return timer_ >= *s.number;
    case Op::FRAME:
    case Op::SPEED:
    case Op::CONTINUE:
    case Op::STOP:
      return true;
  }
  return true;
}

}  // namespace cellnet::arm
