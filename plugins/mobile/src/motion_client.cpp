// SPDX-License-Identifier: Apache-2.0
// One motion over an unreliable link: repeat the setpoint, read reports, time the link out.
#include "cellnet/mobile/motion_client.hpp"

namespace cellnet::mobile {

MotionClient::MotionClient(RobotLink& link, double link_timeout_s, double resend_s)
    : link_(link), link_timeout_s_(link_timeout_s), resend_s_(resend_s) {}

void MotionClient::start(Setpoint setpoint, double now) {
  setpoint.id = setpoint_.id + 1;
  setpoint_ = setpoint;
  active_ = true;
  // The link's clock starts with the first motion: a robot not yet heard from gets a full time-out.
  if (!heard_once_) last_heard_ = now;
  link_.send(setpoint_, now);
  last_sent_ = now;
}

void MotionClient::hold(double now) {
  Setpoint stop;
  stop.mode = MotionMode::HOLD;
  stop.id = setpoint_.id + 1;
  setpoint_ = stop;
  active_ = false;
  link_.send(setpoint_, now);
  last_sent_ = now;
}

MotionOutcome MotionClient::poll(double now) {
  link_.advance(now);
  while (auto report = link_.receive(now)) {
    last_heard_ = now;
    heard_once_ = true;
    last_ = *report;
  }
  const bool confirmed = last_ && last_->setpoint_id == setpoint_.id;
  // Until the robot echoes the setpoint it may not have it: send it again (the radio loses messages).
  if (!confirmed && now - last_sent_ >= resend_s_) {
    link_.send(setpoint_, now);
    last_sent_ = now;
  }
  if (!active_) return MotionOutcome::IDLE;
  if (!link_up(now)) return MotionOutcome::LINK_LOST;
  if (!confirmed) return MotionOutcome::RUNNING;
  switch (last_->state) {
    case MotionState::REACHED:
      return MotionOutcome::REACHED;
    case MotionState::BLOCKED:
      return MotionOutcome::BLOCKED;
    case MotionState::NO_PROGRESS:
      return MotionOutcome::NO_PROGRESS;
    default:
      return MotionOutcome::RUNNING;
  }
}

}  // namespace cellnet::mobile
