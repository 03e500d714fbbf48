// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file How a consumer waits for data: spin briefly, then sleep on a futex the producer wakes.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace cellnet::ipc {

/// How long a consumer spins before it sleeps, and the longest single sleep.
struct WaitPolicy {
  /// Iterations of the spin loop (each a pause instruction) before sleeping; 0 sleeps at once.
  std::uint32_t spin_iterations = 2000;
  /// Upper bound of one futex sleep; the waiter re-checks after it (liveness checks run between sleeps).
  std::chrono::microseconds max_sleep{10000};
  /// Never sleep: poll until the deadline (what the benchmarks use).
  bool busy_poll = false;
};

/// How the supervisor's engine and its device hosts wait for messages: a short spin (an answer that comes
/// back within microseconds is caught awake, without a system call), then futex sleeps of at most 10 ms.
inline constexpr WaitPolicy cell_wait_policy{.spin_iterations = 200, .max_sleep = std::chrono::microseconds(10000)};

/// Registers this process for asymmetric fences (membarrier), so producers need no fence on their fast path.
/// @note Call once per process before producing into a ring that has a sleeping consumer; thread-safe,
/// idempotent.
///       CellSegment and SharedMemory call it for you.
void prepare_process_for_rings() noexcept;

/// True when the kernel provides the expedited global membarrier this process registered for.
bool asymmetric_fence_available() noexcept;

/// The consumer's heavy fence: makes every producer's earlier stores visible before our following loads.
/// @note Slow (an IPI to the CPUs running registered processes); only on the path to sleep.
void heavy_fence() noexcept;

/// The producer's matching light fence: a compiler barrier only.
inline void light_fence() noexcept {
  std::atomic_signal_fence(std::memory_order_seq_cst);
}

/// Blocks while *word == expected, for at most timeout; a shared (not process-private) futex.
/// @note Any thread of any process mapping word may call it; blocks; not real-time safe.
void futex_wait(const std::atomic<std::uint32_t>* word, std::uint32_t expected,
                std::chrono::microseconds timeout) noexcept;

/// Wakes up to count waiters of word.
/// @note Any thread of any process; a system call, so keep it off the fast path.
void futex_wake(const std::atomic<std::uint32_t>* word, int count) noexcept;

/// One pause instruction for spin loops.
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield" ::: "memory");
#endif
}

/// A monotonic clock reading in nanoseconds (CLOCK_MONOTONIC, the same in every process of the machine).
std::uint64_t monotonic_ns() noexcept;

}  // namespace cellnet::ipc
