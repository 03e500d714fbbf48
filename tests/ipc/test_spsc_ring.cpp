// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <sched.h>

#include <array>
#include <cstring>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/spsc_ring.hpp"
#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::make_segment;
using testing::scaled;
using testing::unique_segment;
using testing::wait_child;

std::span<const std::byte> as_bytes_of(const std::uint64_t& value) {
  return std::as_bytes(std::span<const std::uint64_t, 1>(&value, 1));
}

std::uint64_t first_word(const ReceivedFrame& frame) {
  std::uint64_t value = 0;
  std::memcpy(&value, frame.payload, sizeof value);
  return value;
}

/// Fills a payload so that every byte depends on the message number and its position.
void fill_pattern(std::vector<std::byte>& payload, std::uint64_t number) {
  for (std::size_t i = 0; i < payload.size(); ++i) {
    payload[i] = static_cast<std::byte>((number * 131 + i * 7) & 0xFF);
  }
}

bool matches_pattern(std::span<const std::byte> payload, std::uint64_t number) {
  for (std::size_t i = 0; i < payload.size(); ++i) {
    if (payload[i] != static_cast<std::byte>((number * 131 + i * 7) & 0xFF)) {
      return false;
    }
  }
  return true;
}

/// Pushes, retrying on back-pressure; yields so that on two cores the consumer gets to run.
template <std::size_t N>
std::uint64_t push_retrying(SpscRing<N>& ring, std::uint16_t type, std::span<const std::byte> payload) {
  std::uint64_t full = 0;
  while (ring.try_push(type, 1, payload) == PushStatus::FULL) {
    ++full;
    if ((full & 63) == 0) {
      sched_yield();
    } else {
      cpu_relax();
    }
  }
  return full;
}

TEST(SpscRing, PushFailsWhenRingIsFull) {
  auto sut = std::make_unique<SpscRing<256>>();
  for (std::uint64_t i = 0; i < 256; ++i) {
    ASSERT_EQ(sut->try_push(1, 1, as_bytes_of(i)), PushStatus::OK) << i;
  }
  const std::uint64_t one_more = 256;
  EXPECT_EQ(sut->try_push(1, 1, as_bytes_of(one_more)), PushStatus::FULL);
  ReceivedFrame frame;
  ASSERT_EQ(sut->try_pop(frame), PopStatus::OK);
  EXPECT_EQ(first_word(frame), 0U);
  EXPECT_EQ(sut->try_push(1, 1, as_bytes_of(one_more)), PushStatus::OK);
}

TEST(SpscRing, PopReportsEmptyWhenNothingWasPushed) {
  auto sut = std::make_unique<SpscRing<256>>();
  ReceivedFrame frame;
  EXPECT_EQ(sut->try_pop(frame), PopStatus::EMPTY);
  EXPECT_FALSE(sut->has_message());
}

TEST(SpscRing, PushRefusesPayloadLargerThanTheMaximum) {
  auto sut = std::make_unique<SpscRing<256>>();
  std::vector<std::byte> payload(max_message_payload + 1);
  EXPECT_EQ(sut->try_push(1, 1, payload), PushStatus::TOO_LARGE);
  EXPECT_EQ(sut->written_slots(), 0U);
}

TEST(SpscRing, MultiSlotMessageIsFullWhenOnlyPartOfItFits) {
  auto sut = std::make_unique<SpscRing<128>>();
  std::vector<std::byte> big(max_message_payload);
  ASSERT_EQ(sut->try_push(1, 1, big), PushStatus::OK);  // 74 slots
  EXPECT_EQ(sut->try_push(1, 1, big), PushStatus::FULL);
  EXPECT_EQ(sut->written_slots(), max_message_slots);
}

TEST(SpscRing, MultiSlotMessagesArriveWholeAcrossTheWrap) {
  auto sut = std::make_unique<SpscRing<128>>();
  ReceivedFrame frame;
  std::mt19937_64 random(7);
  for (std::uint64_t n = 0; n < 2000; ++n) {
    std::vector<std::byte> payload(random() % (max_message_payload + 1));
    fill_pattern(payload, n);
    ASSERT_EQ(sut->try_push(3, 1, payload), PushStatus::OK);
    ASSERT_EQ(sut->try_pop(frame), PopStatus::OK);
    ASSERT_EQ(frame.header.size, payload.size());
    ASSERT_EQ(frame.header.type, 3);
    ASSERT_TRUE(matches_pattern(frame.bytes(), n)) << "message " << n << " of " << payload.size() << " bytes";
  }
}

TEST(SpscRing, ResetEmptiesTheRingAndRestartsSequences) {
  auto sut = std::make_unique<SpscRing<256>>();
  const std::uint64_t value = 5;
  ASSERT_EQ(sut->try_push(1, 1, as_bytes_of(value)), PushStatus::OK);
  sut->reset();
  ReceivedFrame frame;
  EXPECT_EQ(sut->try_pop(frame), PopStatus::EMPTY);
  ASSERT_EQ(sut->try_push(1, 1, as_bytes_of(value)), PushStatus::OK);
  ASSERT_EQ(sut->try_pop(frame), PopStatus::OK);
  EXPECT_EQ(frame.sequence, 1U);
}

// Ordering and no loss over 10 million messages between two processes (1 million under sanitizers).
TEST(SpscRing, TenMillionMessagesArriveInOrderWithoutLossAcrossProcesses) {
  const std::string name = unique_segment("order");
  CellSegment segment = make_segment(name);
  EndpointRing& sut = segment.layout().endpoints[0].to_engine;
  const std::uint64_t count = scaled(10'000'000);
  const pid_t producer = fork_child([&] {
    auto attached = CellSegment::attach(name);
    if (!attached.ok()) {
      return 2;
    }
    EndpointRing& ring = attached->layout().endpoints[0].to_engine;
    for (std::uint64_t n = 0; n < count; ++n) {
      push_retrying(ring, 1, as_bytes_of(n));
    }
    return 0;
  });
  ReceivedFrame frame;
  WaitPolicy policy;
  std::uint64_t expected = 0;
  std::uint64_t out_of_order = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(100);
  while (expected < count && std::chrono::steady_clock::now() < deadline) {
    if (sut.try_pop(frame) != PopStatus::OK) {
      sut.wait_for_message(policy, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
      continue;
    }
    if (first_word(frame) != expected) {
      ++out_of_order;
    }
    ++expected;
  }
  EXPECT_EQ(wait_child(producer), 0);
  EXPECT_EQ(expected, count);
  EXPECT_EQ(out_of_order, 0U);
  EXPECT_EQ(sut.try_pop(frame), PopStatus::EMPTY);
}

TEST(SpscRing, MultiSlotMessagesCrossProcessesIntact) {
  const std::string name = unique_segment("multi");
  CellSegment segment = make_segment(name);
  EndpointRing& sut = segment.layout().endpoints[1].to_device;
  const std::uint64_t count = scaled(20'000);
  const pid_t producer = fork_child([&] {
    auto attached = CellSegment::attach(name);
    if (!attached.ok()) {
      return 2;
    }
    EndpointRing& ring = attached->layout().endpoints[1].to_device;
    std::mt19937_64 random(11);
    for (std::uint64_t n = 0; n < count; ++n) {
      std::vector<std::byte> payload(random() % (max_message_payload + 1));
      fill_pattern(payload, n);
      push_retrying(ring, 2, payload);
    }
    return 0;
  });
  ReceivedFrame frame;
  std::mt19937_64 random(11);
  std::uint64_t received = 0;
  std::uint64_t corrupt = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (received < count && std::chrono::steady_clock::now() < deadline) {
    if (sut.try_pop(frame) != PopStatus::OK) {
      sut.wait_for_message(WaitPolicy{}, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
      continue;
    }
    const std::size_t size = random() % (max_message_payload + 1);
    if (frame.header.size != size || !matches_pattern(frame.bytes(), received)) {
      ++corrupt;
    }
    ++received;
  }
  EXPECT_EQ(wait_child(producer), 0);
  EXPECT_EQ(received, count);
  EXPECT_EQ(corrupt, 0U);
}

TEST(SpscRing, FullRingPushesBackOnTheProducerAndLosesNothing) {
  const std::string name = unique_segment("backpressure");
  CellSegment segment = make_segment(name);
  EndpointRing& sut = segment.layout().endpoints[2].to_engine;
  testing::SharedWords full_count;
  const std::uint64_t count = 5 * endpoint_ring_capacity;
  const pid_t producer = fork_child([&] {
    auto attached = CellSegment::attach(name);
    if (!attached.ok()) {
      return 2;
    }
    EndpointRing& ring = attached->layout().endpoints[2].to_engine;
    std::uint64_t full = 0;
    for (std::uint64_t n = 0; n < count; ++n) {
      full += push_retrying(ring, 1, as_bytes_of(n));
    }
    full_count[0].store(full);
    return 0;
  });
  // A slow consumer: the ring fills while we sleep.
  ReceivedFrame frame;
  std::uint64_t expected = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (expected < count && std::chrono::steady_clock::now() < deadline) {
    if (expected % endpoint_ring_capacity == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (sut.try_pop(frame) == PopStatus::OK) {
      ASSERT_EQ(first_word(frame), expected);
      ++expected;
    }
  }
  EXPECT_EQ(wait_child(producer), 0);
  EXPECT_EQ(expected, count);
  EXPECT_GT(full_count[0].load(), 0U) << "the producer never saw back-pressure";
}

TEST(SpscRing, SleepingConsumerIsWokenByTheProducer) {
  const std::string name = unique_segment("wake");
  CellSegment segment = make_segment(name);
  EndpointRing& sut = segment.layout().endpoints[3].to_engine;
  const pid_t producer = fork_child([&] {
    auto attached = CellSegment::attach(name);
    if (!attached.ok()) {
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const std::uint64_t value = 42;
    return attached->layout().endpoints[3].to_engine.try_push(1, 1, as_bytes_of(value)) == PushStatus::OK ? 0
                                                                                                          : 3;
  });
  WaitPolicy policy;
  policy.spin_iterations = 0;
  policy.max_sleep = std::chrono::seconds(20);  // only a wake ends the sleep early
  const auto start = std::chrono::steady_clock::now();
  const bool woke = sut.wait_for_message(policy, start + std::chrono::seconds(20));
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(woke);
  EXPECT_LT(waited, std::chrono::seconds(5));
  EXPECT_EQ(wait_child(producer), 0);
  ReceivedFrame frame;
  ASSERT_EQ(sut.try_pop(frame), PopStatus::OK);
  EXPECT_EQ(first_word(frame), 42U);
}

TEST(SpscRing, WaitReturnsFalseAtTheDeadlineWhenNothingComes) {
  auto sut = std::make_unique<SpscRing<256>>();
  WaitPolicy policy;
  policy.spin_iterations = 10;
  EXPECT_FALSE(
      sut->wait_for_message(policy, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)));
}

}  // namespace
}  // namespace cellnet::ipc
