// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one way the cell sends into a ring that may be full: wait a bounded time, then drop and count.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "cellnet/ipc/message.hpp"

namespace cellnet::runtime::detail {

/// A full ring is back-pressure: its reader is behind. The sender pauses this long between tries...
inline constexpr auto BACK_PRESSURE_PAUSE = std::chrono::microseconds(200);
/// ...and gives up after this long: a reader that drains nothing for half a second is hung or gone (the liveness
/// checks deal with it), and a sender that waited longer would stall everything it serves.
inline constexpr auto BACK_PRESSURE_LIMIT = std::chrono::milliseconds(500);

/// Sends `message` into `ring`, waiting out back-pressure up to BACK_PRESSURE_LIMIT; calls `while_waiting()`
/// before each pause (a heartbeat, a doorbell) and stops waiting early when it returns false. A message that could
/// not be sent adds one to `dropped`. Returns true when it was sent.
/// @note The ring's one producer thread; blocks at most BACK_PRESSURE_LIMIT.
template <std::size_t Capacity, class WhileWaiting>
bool send_or_drop(ipc::SpscRing<Capacity>& ring, const ipc::Message& message, std::atomic<std::uint64_t>& dropped,
                  WhileWaiting&& while_waiting) {
  const auto give_up = std::chrono::steady_clock::now() + BACK_PRESSURE_LIMIT;
  while (ipc::send(ring, message) == ipc::PushStatus::FULL) {
    if (!while_waiting() || std::chrono::steady_clock::now() >= give_up) {
      dropped.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    std::this_thread::sleep_for(BACK_PRESSURE_PAUSE);
  }
  return true;
}

}  // namespace cellnet::runtime::detail
