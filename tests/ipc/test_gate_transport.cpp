// SPDX-License-Identifier: Apache-2.0
// The gate board of a split cell: real shared memory, the controllers in real processes.
#include "cellnet/ipc/gate_transport.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "gate_checks.hpp"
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
      return testing::send_counting_updates(*transport.value(), static_cast<std::uint32_t>(me), UPDATES);
    }));
  }
  auto receiver = ShmGateTransport::open(cell, controllers, 0);
  ASSERT_TRUE(receiver.ok()) << receiver.error().message;
  testing::expect_counting_updates_in_order(*receiver.value(), UPDATES);
  for (pid_t p : senders) EXPECT_EQ(wait_child(p), 0);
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
