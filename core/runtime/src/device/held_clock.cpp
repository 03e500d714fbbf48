// SPDX-License-Identifier: Apache-2.0
#include "device/held_clock.hpp"

#include "device/device_host.hpp"

namespace cellnet::runtime::detail {

double HeldClock::now() const {
  std::lock_guard lock(mutex_);
  return (held_ ? held_at_ : clock_.now()) - held_total_;
}

bool HeldClock::hold() {
  std::lock_guard lock(mutex_);
  if (held_) return false;
  held_ = true;
  held_at_ = clock_.now();
  return true;
}

bool HeldClock::release() {
  std::lock_guard lock(mutex_);
  if (!held_) return false;
  held_ = false;
  held_total_ += clock_.now() - held_at_;
  return true;
}

bool HeldClock::held() const {
  std::lock_guard lock(mutex_);
  return held_;
}

}  // namespace cellnet::runtime::detail
