// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <thread>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/endpoint.hpp"
#include "cellnet/ipc/message.hpp"
#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::make_segment;
using testing::SharedWords;
using testing::unique_segment;
using testing::wait_child;

constexpr auto generous = testing::under_sanitizer() ? std::chrono::seconds(60) : std::chrono::seconds(20);

/// Polls the monitor until an event of kind arrives for endpoint (or the deadline passes).
std::optional<PeerEvent> wait_for(PeerMonitor& monitor, PeerEventKind kind, EndpointId endpoint,
                                  std::chrono::milliseconds limit = generous) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    for (PeerEvent& event : monitor.poll()) {
      if (event.kind == kind && event.endpoint == endpoint) {
        return event;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::nullopt;
}

std::span<const std::byte> bytes_of(const std::uint64_t& value) {
  return std::as_bytes(std::span<const std::uint64_t, 1>(&value, 1));
}

/// A device process: attaches to endpoint 0, sends numbered heartbeats forever, counting each commit in
/// shared[0].
int endless_producer(const std::string& name, SharedWords& shared) {
  auto segment = CellSegment::attach(name);
  if (!segment.ok()) {
    return 2;
  }
  auto endpoint = EndpointHandle::attach(segment.value(), 0, "producer");
  if (!endpoint.ok()) {
    return 3;
  }
  for (std::uint64_t n = 0;; ++n) {
    while (endpoint->to_engine().try_push(1, 1, bytes_of(n)) == PushStatus::FULL) {
      cpu_relax();
    }
    shared[0].store(n + 1, std::memory_order_release);
    endpoint->beat();
  }
}

TEST(PeerLiveness, KilledProducerIsDetectedAsLostAndEveryCommittedMessageIsKept) {
  const std::string name = unique_segment("kill");
  CellSegment segment = make_segment(name);
  PeerMonitor sut(segment, std::chrono::milliseconds(0));  // process death only, no heartbeat limit
  SharedWords shared;
  const pid_t producer = fork_child([&] { return endless_producer(name, shared); });
  ASSERT_TRUE(wait_for(sut, PeerEventKind::ATTACHED, 0).has_value());
  EndpointRing& ring = segment.layout().endpoints[0].to_engine;
  ReceivedFrame frame;
  std::uint64_t expected = 0;
  bool in_order = true;
  // Consume a while (the ring is often full, so the kill lands in the middle of pushes).
  while (shared[0].load() < 200000) {
    if (ring.try_pop(frame) == PopStatus::OK) {
      std::uint64_t value = 0;
      std::memcpy(&value, frame.payload, sizeof value);
      in_order = in_order && value == expected;
      ++expected;
    }
    if (expected % 4096 == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  ASSERT_EQ(kill(producer, SIGKILL), 0);
  EXPECT_EQ(wait_child(producer), 128 + SIGKILL);
  const std::uint64_t reported =
      shared[0].load();  // commits the producer reported; at most one more happened
  const auto lost = wait_for(sut, PeerEventKind::LOST, 0);
  ASSERT_TRUE(lost.has_value());
  EXPECT_NE(lost->reason.find("exited"), std::string::npos) << lost->reason;
  EXPECT_EQ(lost->pid, producer);
  while (ring.try_pop(frame) == PopStatus::OK) {
    std::uint64_t value = 0;
    std::memcpy(&value, frame.payload, sizeof value);
    in_order = in_order && value == expected;
    ++expected;
  }
  EXPECT_TRUE(in_order);
  EXPECT_GE(expected, reported);
  EXPECT_LE(expected, reported + 1);
}

/// A device process attached to endpoint 5 that beats every `period` until shared[0] is set (never, for
/// period 0: alive and hung).
pid_t beating_device(const std::string& name, SharedWords& shared, std::chrono::milliseconds period) {
  return fork_child([&] {
    auto attached = CellSegment::attach(name);
    if (!attached.ok()) {
      return 2;
    }
    auto endpoint = EndpointHandle::attach(attached.value(), 5, "beats");
    if (!endpoint.ok()) {
      return 3;
    }
    auto last = std::chrono::steady_clock::now();
    while (shared[0].load() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (period.count() > 0 && std::chrono::steady_clock::now() - last >= period) {
        endpoint.value().beat();
        last = std::chrono::steady_clock::now();
      }
    }
    return 0;
  });
}

TEST(PeerLiveness, PeerThatStopsBeatingIsLostAfterSeveralHeartbeatLimits) {
  const std::string name = unique_segment("hang");
  CellSegment segment = make_segment(name);
  PeerMonitor sut(segment, std::chrono::milliseconds(testing::under_sanitizer() ? 200 : 40));
  SharedWords shared;
  const pid_t device = beating_device(name, shared, std::chrono::milliseconds(0));
  ASSERT_TRUE(wait_for(sut, PeerEventKind::ATTACHED, 5).has_value());
  const auto start = std::chrono::steady_clock::now();
  const auto lost = wait_for(sut, PeerEventKind::LOST, 5);
  ASSERT_TRUE(lost.has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - start, sut.hung_limit());
  EXPECT_NE(lost->reason.find("no heartbeat"), std::string::npos) << lost->reason;
  shared[0].store(1);
  EXPECT_EQ(wait_child(device), 0);
}

TEST(PeerLiveness, PeerThatBeatsLaterThanTheLimitIsNotLost) {
  const std::string name = unique_segment("slow");
  CellSegment segment = make_segment(name);
  const std::chrono::milliseconds limit(200);
  PeerMonitor sut(segment, limit);
  SharedWords shared;
  // Every beat comes a fifth of a limit late: slow, not hung.
  const pid_t device = beating_device(name, shared, limit * 6 / 5);
  ASSERT_TRUE(wait_for(sut, PeerEventKind::ATTACHED, 5).has_value());
  const auto end = std::chrono::steady_clock::now() + 4 * limit;
  bool lost = false;
  while (std::chrono::steady_clock::now() < end && !lost) {
    for (const PeerEvent& e : sut.poll()) lost = lost || e.kind == PeerEventKind::LOST;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_FALSE(lost);
  shared[0].store(1);
  EXPECT_EQ(wait_child(device), 0);
}

TEST(PeerLiveness, ReturningPeerGetsItsRingsResetUnderANewGeneration) {
  const std::string name = unique_segment("return");
  CellSegment segment = make_segment(name);
  PeerMonitor sut(segment, std::chrono::milliseconds(0));
  SharedWords shared;
  // First life: sends 10 messages nobody reads, then dies.
  const pid_t first = fork_child([&] {
    auto attached = CellSegment::attach(name);
    auto endpoint = EndpointHandle::attach(attached.value(), 2, "device");
    if (!endpoint.ok()) {
      return 3;
    }
    for (std::uint64_t n = 0; n < 10; ++n) {
      (void)endpoint->to_engine().try_push(1, 1, bytes_of(n));
    }
    shared[0].store(endpoint->generation());
    kill(getpid(), SIGKILL);
    return 0;
  });
  const auto attached_first = wait_for(sut, PeerEventKind::ATTACHED, 2);
  ASSERT_TRUE(attached_first.has_value());
  EXPECT_EQ(wait_child(first), 128 + SIGKILL);
  ASSERT_TRUE(wait_for(sut, PeerEventKind::LOST, 2).has_value());
  // Second life: one message, 1000.
  const pid_t second = fork_child([&] {
    auto attached = CellSegment::attach(name);
    auto endpoint = EndpointHandle::attach(attached.value(), 2, "device");
    if (!endpoint.ok()) {
      return 3;
    }
    const std::uint64_t value = 1000;
    (void)endpoint->to_engine().try_push(1, 1, bytes_of(value));
    shared[1].store(endpoint->generation());
    while (shared[2].load() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return endpoint->connected() ? 0 : 4;
  });
  const auto returned = wait_for(sut, PeerEventKind::ATTACHED, 2);
  ASSERT_TRUE(returned.has_value());
  EXPECT_TRUE(returned->returned);
  EXPECT_GT(returned->generation, attached_first->generation);
  EndpointRing& ring = segment.layout().endpoints[2].to_engine;
  ReceivedFrame frame;
  const auto deadline = std::chrono::steady_clock::now() + generous;
  while (ring.try_pop(frame) != PopStatus::OK && std::chrono::steady_clock::now() < deadline) {
  }
  std::uint64_t value = 0;
  std::memcpy(&value, frame.payload, sizeof value);
  EXPECT_EQ(value, 1000U) << "a stale message of the first life was read";
  EXPECT_EQ(ring.try_pop(frame), PopStatus::EMPTY);
  shared[2].store(1);
  EXPECT_EQ(wait_child(second), 0);
  EXPECT_GT(shared[1].load(), shared[0].load());
}

TEST(PeerLiveness, SecondAttachToALiveEndpointIsRefused) {
  const std::string name = unique_segment("twice");
  CellSegment segment = make_segment(name);
  PeerMonitor monitor(segment, std::chrono::milliseconds(0));
  SharedWords shared;
  const pid_t holder = fork_child([&] {
    auto attached = CellSegment::attach(name);
    auto endpoint = EndpointHandle::attach(attached.value(), 1, "first");
    if (!endpoint.ok()) {
      return 3;
    }
    shared[0].store(1);
    while (shared[1].load() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return 0;
  });
  ASSERT_TRUE(wait_for(monitor, PeerEventKind::ATTACHED, 1).has_value());
  while (shared[0].load() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const pid_t intruder = fork_child([&] {
    auto attached = CellSegment::attach(name);
    auto sut = EndpointHandle::attach(attached.value(), 1, "second", std::chrono::milliseconds(100));
    return !sut.ok() && sut.error().code == ErrorCode::ALREADY_RUNNING ? 0 : 1;
  });
  EXPECT_EQ(wait_child(intruder), 0);
  shared[1].store(1);
  EXPECT_EQ(wait_child(holder), 0);
}

TEST(PeerLiveness, DeviceThatOutlivesItsSupervisorReattachesToTheResumedOne) {
  const std::string name = unique_segment("outlive");
  SharedWords shared;  // [0] first supervisor ready, [1] device attached, [2] device re-attached, [3] stop
  const pid_t first_supervisor = fork_child([&] {
    SegmentOptions options;
    options.name = name;
    auto segment = CellSegment::create(options);
    if (!segment.ok()) {
      return 2;
    }
    PeerMonitor monitor(segment.value(), std::chrono::milliseconds(0));
    shared[0].store(1);
    for (;;) {  // until killed
      (void)monitor.poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  while (shared[0].load() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const pid_t device = fork_child([&] {
    auto segment = CellSegment::attach(name);
    if (!segment.ok()) {
      return 2;
    }
    std::optional<EndpointHandle> endpoint;
    auto first = EndpointHandle::attach(segment.value(), 0, "survivor");
    if (!first.ok()) {
      return 3;
    }
    endpoint.emplace(std::move(first).value());
    shared[1].store(1);
    while (endpoint->connected()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    endpoint.reset();  // drop the old attachment (and its lock) before attaching again
    auto second = EndpointHandle::attach(segment.value(), 0, "survivor", generous);
    if (!second.ok()) {
      return 4;
    }
    const std::uint64_t value = 77;
    if (second->to_engine().try_push(1, 1, bytes_of(value)) != PushStatus::OK) {
      return 5;
    }
    shared[2].store(1);
    while (shared[3].load() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return 0;
  });
  while (shared[1].load() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(kill(first_supervisor, SIGKILL), 0);
  EXPECT_EQ(wait_child(first_supervisor), 128 + SIGKILL);
  SegmentOptions options;
  options.name = name;
  options.resume = true;
  auto resumed = CellSegment::create(options);
  ASSERT_TRUE(resumed.ok()) << resumed.error().message;
  EXPECT_EQ(resumed->origin(), SegmentOrigin::RESUMED);
  PeerMonitor sut(resumed.value(), std::chrono::milliseconds(0));
  const auto reattached = wait_for(sut, PeerEventKind::ATTACHED, 0);
  ASSERT_TRUE(reattached.has_value());
  EXPECT_EQ(reattached->pid, device);
  EndpointRing& ring = resumed->layout().endpoints[0].to_engine;
  ReceivedFrame frame;
  const auto deadline = std::chrono::steady_clock::now() + generous;
  while (ring.try_pop(frame) != PopStatus::OK && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  std::uint64_t value = 0;
  std::memcpy(&value, frame.payload, sizeof value);
  EXPECT_EQ(value, 77U);
  shared[3].store(1);
  EXPECT_EQ(wait_child(device), 0);
}

TEST(PeerLiveness, CleanDetachIsReportedAsDetachedNotLost) {
  const std::string name = unique_segment("detach");
  CellSegment segment = make_segment(name);
  PeerMonitor sut(segment, std::chrono::milliseconds(0));
  const pid_t device = fork_child([&] {
    auto attached = CellSegment::attach(name);
    auto endpoint = EndpointHandle::attach(attached.value(), 4, "polite");
    return endpoint.ok() ? 0 : 3;  // the handle detaches when it goes out of scope
  });
  ASSERT_TRUE(wait_for(sut, PeerEventKind::ATTACHED, 4).has_value());
  EXPECT_EQ(wait_child(device), 0);
  EXPECT_TRUE(wait_for(sut, PeerEventKind::DETACHED, 4).has_value());
  EXPECT_FALSE(wait_for(sut, PeerEventKind::LOST, 4, std::chrono::milliseconds(50)).has_value());
}

TEST(PeerLiveness, AttachTimesOutWhenNoSupervisorAnswers) {
  const std::string name = unique_segment("noanswer");
  CellSegment segment = make_segment(name);
  auto sut = EndpointHandle::attach(segment, 3, "lonely", std::chrono::milliseconds(50));
  ASSERT_FALSE(sut.ok());
  EXPECT_EQ(sut.error().code, ErrorCode::TIMEOUT);
}

}  // namespace
}  // namespace cellnet::ipc
