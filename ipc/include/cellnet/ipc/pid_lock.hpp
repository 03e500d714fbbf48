// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A lock in shared memory for work of microseconds between processes, which survives a holder that died.

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>

#include "cellnet/ipc/wait_policy.hpp"

namespace cellnet::ipc {

/// A PidLock's word in shared memory: the holder's pid, 0 when free.
using PidLockWord = std::atomic<std::int32_t>;

/// Holds a PidLockWord for as long as it lives. A waiter spins; now and then (about every million spins, a
/// fraction of a second) it asks whether the holder still lives and takes over the lock of one that died.
/// @note Any thread of any process; blocks while another holder lives. Not reentrant.
class PidLock {
 public:
  explicit PidLock(PidLockWord& word) noexcept : word_(word) {
    const auto me = static_cast<std::int32_t>(::getpid());
    std::uint64_t spins = 0;
    for (std::int32_t holder = 0; !word_.compare_exchange_weak(holder, me, std::memory_order_acquire); holder = 0) {
      if (holder != 0 && ++spins % (1U << 20) == 0 && ::kill(holder, 0) != 0 && errno == ESRCH &&
          word_.compare_exchange_strong(holder, me, std::memory_order_acquire)) {
        return;  // its holder died holding it
      }
      cpu_relax();
    }
  }
  ~PidLock() { word_.store(0, std::memory_order_release); }
  PidLock(const PidLock&) = delete;
  PidLock& operator=(const PidLock&) = delete;

 private:
  PidLockWord& word_;
};

}  // namespace cellnet::ipc
