// The gate board of a split cell: real shared memory, the controllers in real processes.
#include "cellnet/ipc/gate_transport.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::unique_cell;
using testing::wait_child;

constexpr std::uint32_t UPDATES = 5000;  // far more than a ring holds: the sender backs up and flushes

TEST(GateTransport, UpdatesCrossProcessesInOrderAndNoneIsLostWhenARingIsFull) {
  const std::string cell = unique_cell("gates");
  ASSERT_TRUE(ShmGateTransport::create_board(cell, 3).ok());
  const std::vector<std::string> controllers{"arm", "mobile", "tracking"};
  // Two senders, each in its own process, to controller 0.
  std::vector<pid_t> senders;
  for (std::size_t me : {1U, 2U}) {
    senders.push_back(fork_child([&, me] {
      auto transport = ShmGateTransport::open(cell, controllers, me);
      if (!transport) return 2;
      for (std::uint32_t i = 0; i < UPDATES; ++i) transport.value()->send(0, {static_cast<std::uint32_t>(me), i});
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!transport.value()->flush()) {
        if (std::chrono::steady_clock::now() > deadline) return 3;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      return transport.value()->sent() == UPDATES ? 0 : 4;
    }));
  }
  auto receiver = ShmGateTransport::open(cell, controllers, 0);
  ASSERT_TRUE(receiver.ok()) << receiver.error().message;
  std::uint32_t next[3] = {0, 0, 0};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((next[1] < UPDATES || next[2] < UPDATES) && std::chrono::steady_clock::now() < deadline) {
    GateUpdate u;
    if (!receiver.value()->receive(u)) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));  // let the senders fill the rings
      continue;
    }
    ASSERT_TRUE(u.link == 1 || u.link == 2) << u.link;
    ASSERT_EQ(u.value, next[u.link]) << "controller " << u.link << "'s updates arrive in the order sent";
    ++next[u.link];
  }
  for (pid_t p : senders) EXPECT_EQ(wait_child(p), 0);
  EXPECT_EQ(next[1], UPDATES);
  EXPECT_EQ(next[2], UPDATES);
  EXPECT_EQ(receiver.value()->received(), 2 * UPDATES);
  EXPECT_FALSE(receiver.value()->pending());
  EXPECT_TRUE(ShmGateTransport::remove_board(cell));
}

TEST(GateTransport, ABoardOfAnotherSplitIsRefused) {
  const std::string cell = unique_cell("gates");
  ASSERT_TRUE(ShmGateTransport::create_board(cell, 2).ok());
  auto wrong = ShmGateTransport::open(cell, {"a", "b", "c"}, 0);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("another split"), std::string::npos) << wrong.error().message;
  EXPECT_TRUE(ShmGateTransport::remove_board(cell));
  auto missing = ShmGateTransport::open(cell, {"a", "b"}, 0);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("--split-by controller"), std::string::npos) << missing.error().message;
  EXPECT_FALSE(ShmGateTransport::create_board(cell, max_controllers + 1).ok());
}

}  // namespace
}  // namespace cellnet::ipc
