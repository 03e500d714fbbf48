// SPDX-License-Identifier: Apache-2.0
#pragma once
// What every GateTransport must do, checked the same way for each: updates from two senders (controllers 1
// and 2, the link naming the sender, the value counting up) arrive at controller 0 in order and all of them.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <thread>

#include "cellnet/ipc/gate_transport.hpp"

namespace cellnet::ipc::testing {

/// Sends `updates` updates {me, 0..updates-1} to controller 0 and flushes until all went (at most 60 s): the
/// exit status of a sender process (0 when every update was sent).
inline int send_counting_updates(GateTransport& transport, std::uint32_t me, std::uint32_t updates) {
  for (std::uint32_t i = 0; i < updates; ++i) transport.send(0, {me, i});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!transport.flush()) {
    if (std::chrono::steady_clock::now() > deadline) return 3;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return transport.sent() == updates ? 0 : 4;
}

/// Receives at `receiver` (controller 0) until both senders' `updates` came (at most 60 s), each sender's in
/// the order sent.
inline void expect_counting_updates_in_order(GateTransport& receiver, std::uint32_t updates) {
  std::uint32_t next[3] = {0, 0, 0};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((next[1] < updates || next[2] < updates) && std::chrono::steady_clock::now() < deadline) {
    GateUpdate u;
    if (!receiver.receive(u)) {
      receiver.flush();  // a transport that says when it is ready says it from here
      std::this_thread::sleep_for(std::chrono::microseconds(100));  // let the senders fill the rings
      continue;
    }
    ASSERT_TRUE(u.link == 1 || u.link == 2) << u.link;
    ASSERT_EQ(u.value, next[u.link]) << "controller " << u.link << "'s updates arrive in the order sent";
    ++next[u.link];
  }
  EXPECT_EQ(next[1], updates);
  EXPECT_EQ(next[2], updates);
  EXPECT_EQ(receiver.received(), 2 * updates);
  EXPECT_FALSE(receiver.pending());
}

}  // namespace cellnet::ipc::testing
