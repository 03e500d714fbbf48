// SPDX-License-Identifier: Apache-2.0
#include "cellnet/ipc/wait_policy.hpp"

#include <linux/futex.h>
#include <linux/membarrier.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <ctime>
#include <mutex>

namespace cellnet::ipc {
namespace {

// The pid that registered; a forked child is another process and registers again (the registration belongs to
// the address space, and a child gets a new one).
std::atomic<pid_t> registered_pid{0};
std::atomic<bool> membarrier_registered{false};
std::mutex registration_mutex;

}  // namespace

void prepare_process_for_rings() noexcept {
  const std::lock_guard lock(registration_mutex);
  if (registered_pid.load(std::memory_order_relaxed) == getpid()) {
    return;
  }
  registered_pid.store(getpid(), std::memory_order_relaxed);
  membarrier_registered.store(false, std::memory_order_release);
  const long commands = syscall(SYS_membarrier, MEMBARRIER_CMD_QUERY, 0, 0);
  if (commands < 0 || (commands & MEMBARRIER_CMD_GLOBAL_EXPEDITED) == 0) {
    return;
  }
  if (syscall(SYS_membarrier, MEMBARRIER_CMD_REGISTER_GLOBAL_EXPEDITED, 0, 0) == 0) {
    membarrier_registered.store(true, std::memory_order_release);
  }
}

bool asymmetric_fence_available() noexcept {
  return membarrier_registered.load(std::memory_order_acquire);
}

void heavy_fence() noexcept {
  // The global expedited command reaches every process that registered, whether or not we did; when the
  // kernel lacks it the waiter still bounds each sleep by WaitPolicy::max_sleep, so a missed wake costs
  // latency, not data.
  std::atomic_thread_fence(std::memory_order_seq_cst);
  if (syscall(SYS_membarrier, MEMBARRIER_CMD_GLOBAL_EXPEDITED, 0, 0) != 0) {
    std::atomic_thread_fence(std::memory_order_seq_cst);
  }
}

void futex_wait(const std::atomic<std::uint32_t>* word, std::uint32_t expected,
                std::chrono::microseconds timeout) noexcept {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t),
                "a futex is a plain 32-bit word");
  timespec relative{};
  relative.tv_sec = static_cast<time_t>(timeout.count() / 1000000);
  relative.tv_nsec = static_cast<long>((timeout.count() % 1000000) * 1000);
  // Shared futex (no FUTEX_PRIVATE_FLAG): the word lives in memory mapped by several processes.
  syscall(SYS_futex, reinterpret_cast<const std::uint32_t*>(word), FUTEX_WAIT, expected, &relative, nullptr,
          0);
}

void futex_wake(const std::atomic<std::uint32_t>* word, int count) noexcept {
  syscall(SYS_futex, reinterpret_cast<const std::uint32_t*>(word), FUTEX_WAKE, count, nullptr, nullptr, 0);
}

std::uint64_t monotonic_ns() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::uint64_t>(now.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(now.tv_nsec);
}

}  // namespace cellnet::ipc
