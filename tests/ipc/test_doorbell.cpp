// SPDX-License-Identifier: Apache-2.0
// The engine's doorbell across real processes: a waiter in one process sleeps on the futex word in shared
// memory and a ring from another process wakes it (FUTEX_WAKE on shared memory, not a private futex).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cellnet/ipc/doorbell.hpp"
#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::wait_child;
using Clock = std::chrono::steady_clock;

/// A doorbell and a flag in memory shared with forked children.
struct SharedBell {
  Doorbell bell;
  std::atomic<std::uint32_t> flag{0};
};

SharedBell* make_shared_bell() {
  void* memory = mmap(nullptr, sizeof(SharedBell), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  return new (memory) SharedBell();
}

TEST(Doorbell, RingFromAnotherProcessWakesASleepingWaiterLongBeforeItsSleepEnds) {
  prepare_process_for_rings();
  SharedBell* sut = make_shared_bell();
  // No spin and one sleep of up to 30 s: only the ring can end the wait early.
  const WaitPolicy sleep_only{.spin_iterations = 0, .max_sleep = std::chrono::seconds(30)};
  const pid_t waiter = fork_child([&] {
    prepare_process_for_rings();
    const auto start = Clock::now();
    const bool woke = sut->bell.wait(sleep_only, start + std::chrono::seconds(30),
                                     [&] { return sut->flag.load(std::memory_order_acquire) != 0; });
    const auto waited = Clock::now() - start;
    return woke && waited < std::chrono::seconds(10) ? 0 : 1;
  });
  ASSERT_GT(waiter, 0);
  // Let the child reach its sleep (generous on a loaded machine); ringing earlier is also correct.
  const auto give_up = Clock::now() + std::chrono::seconds(10);
  while (sut->bell.sleeping.load() == 0 && Clock::now() < give_up) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  sut->flag.store(1, std::memory_order_release);
  sut->bell.ring();
  EXPECT_EQ(wait_child(waiter), 0) << "the waiter did not wake on the ring";
  munmap(sut, sizeof(SharedBell));
}

TEST(Doorbell, WaitWithoutARingReturnsFalseAtItsDeadline) {
  prepare_process_for_rings();
  Doorbell sut;
  const auto start = Clock::now();
  EXPECT_FALSE(sut.wait(cell_wait_policy, start + std::chrono::milliseconds(30), [] { return false; }));
  EXPECT_GE(Clock::now() - start, std::chrono::milliseconds(30));
  EXPECT_EQ(sut.sleeping.load(), 0U) << "a waiter that left does not ask to be woken";
}

TEST(Doorbell, WaitReturnsAtOnceWhenWorkIsAlreadyThere) {
  Doorbell sut;
  const auto start = Clock::now();
  EXPECT_TRUE(sut.wait(cell_wait_policy, start + std::chrono::seconds(30), [] { return true; }));
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
}

}  // namespace
}  // namespace cellnet::ipc
