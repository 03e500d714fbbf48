// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A doorbell in shared memory: many producers (devices, the control thread) ring it after pushing
/// into their own rings; one consumer (the engine) waits on it for all of them at once.
///
/// The handshake is the one each SpscRing uses for its own sleeper: the waiter announces that it sleeps,
/// takes the heavy fence and checks its rings once more; a producer, after its light fence, wakes the
/// futex only when the waiter announced sleep. So a producer's fast path is one relaxed load, and no
/// message is left waiting: either the waiter sees the message or the producer sees the waiter.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstdint>

#include "cellnet/ipc/spsc_ring.hpp"
#include "cellnet/ipc/wait_policy.hpp"

namespace cellnet::ipc {

/// One wake-up word for a consumer that serves several rings (FUTEX_WAKE on shared memory, not private).
struct alignas(cache_line_size) Doorbell {
  std::atomic<std::uint32_t> ticket{0};    ///< the futex word: bumped by each ring that finds a sleeper
  std::atomic<std::uint32_t> sleeping{0};  ///< 1 while the consumer is on its way to sleep or asleep

  /// Wakes the consumer if it sleeps; call after the push that it should see.
  /// @note Any thread of any process mapping the bell; no system call unless the consumer sleeps;
  ///       real-time safe on the fast path.
  void ring() noexcept {
    light_fence();
    if (sleeping.load(std::memory_order_relaxed) != 0) {
      ticket.fetch_add(1, std::memory_order_release);
      futex_wake(&ticket, INT_MAX);
    }
  }

  /// Waits until ready() is true or the deadline passes: spins per the policy, then sleeps on the futex
  /// (each sleep at most policy.max_sleep, so a missed wake costs latency, never a message).
  /// Returns ready()'s last answer.
  /// @note The one consumer thread; blocks (that is its purpose).
  template <class Ready>
  bool wait(const WaitPolicy& policy, std::chrono::steady_clock::time_point deadline, Ready&& ready) noexcept {
    for (std::uint32_t i = 0; i < policy.spin_iterations || policy.busy_poll; ++i) {
      if (ready()) return true;
      cpu_relax();
      if ((i & 1023U) == 1023U && std::chrono::steady_clock::now() >= deadline) return false;
    }
    for (;;) {
      const std::uint32_t seen = ticket.load(std::memory_order_acquire);
      sleeping.store(1, std::memory_order_relaxed);
      heavy_fence();  // pairs with ring()'s light fence
      if (ready()) {
        sleeping.store(0, std::memory_order_relaxed);
        return true;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        sleeping.store(0, std::memory_order_relaxed);
        return false;
      }
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
      futex_wait(&ticket, seen, std::min(left + std::chrono::microseconds(1), policy.max_sleep));
      sleeping.store(0, std::memory_order_relaxed);
      if (ready()) return true;
    }
  }
};
static_assert(sizeof(Doorbell) == cache_line_size);

}  // namespace cellnet::ipc
