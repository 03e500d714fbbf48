// SPDX-License-Identifier: Apache-2.0
// The lock between processes that guards a segment's variable table while parts define their variables.
#include "cellnet/ipc/pid_lock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::wait_child;

/// A lock word and a plain counter it guards, in memory shared with forked children.
struct Shared {
  PidLockWord word{0};
  std::uint64_t counter = 0;  // deliberately not atomic: only the lock keeps increments whole
};

Shared* map_shared() {
  void* memory = mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  return new (memory) Shared();
}

TEST(PidLock, TwoProcessesNeverHoldItAtOnce) {
  Shared* shared = map_shared();
  constexpr int INCREMENTS = 200000;
  const auto add = [shared] {
    for (int i = 0; i < INCREMENTS; ++i) {
      const PidLock lock(shared->word);
      const std::uint64_t seen = shared->counter;
      std::atomic_signal_fence(std::memory_order_seq_cst);  // a read and a write, not one increment
      shared->counter = seen + 1;
    }
    return 0;
  };
  const pid_t other = fork_child(add);
  add();
  EXPECT_EQ(wait_child(other), 0);
  EXPECT_EQ(shared->counter, 2U * INCREMENTS);
  EXPECT_EQ(shared->word.load(), 0) << "free once both are done";
  munmap(shared, sizeof(Shared));
}

TEST(PidLock, TheLockOfAHolderThatDiedIsTakenOver) {
  Shared* shared = map_shared();
  const pid_t holder = fork_child([shared] {
    auto* lock = new PidLock(shared->word);  // never destroyed: the process dies holding it
    (void)lock;
    _exit(0);
    return 0;
  });
  EXPECT_EQ(wait_child(holder), 0);
  ASSERT_EQ(shared->word.load(), holder) << "the dead process still holds it";
  // Taken in a child, so a lock that is never taken over fails the test instead of hanging it.
  const pid_t taker = fork_child([shared] {
    const PidLock lock(shared->word);
    return shared->word.load() == getpid() ? 0 : 1;
  });
  int status = 0;
  pid_t done = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((done = waitpid(taker, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (done == 0) {
    kill(taker, SIGKILL);
    waitpid(taker, &status, 0);
  }
  ASSERT_EQ(done, taker) << "the lock was not taken over within a minute";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(shared->word.load(), 0);
  munmap(shared, sizeof(Shared));
}

}  // namespace
}  // namespace cellnet::ipc
