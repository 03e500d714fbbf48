// SPDX-License-Identifier: Apache-2.0
// The DDS gate transport: real Cyclone DDS participants in real processes, on the loopback-only configuration.
#include "cellnet/ipc/dds_gate_transport.hpp"

#include <gtest/gtest.h>
#include <signal.h>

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

constexpr std::uint32_t UPDATES = 5000;

/// A domain of its own for each test process, so tests run side by side do not discover each other.
DdsSettings test_settings() {
  DdsSettings settings;
  settings.domain = 1 + static_cast<std::uint32_t>(getpid() % 200);
  settings.lease = std::chrono::milliseconds(1000);
  return settings;
}

TEST(DdsGateTransport, UpdatesCrossProcessesInOrderAndNoneIsLost) {
  const std::string cell = unique_cell("ddsgates");
  const std::vector<std::string> controllers{"arm", "mobile", "tracking"};
  const DdsSettings settings = test_settings();
  // Forked before this process touches DDS: each sender is a participant of its own.
  std::vector<pid_t> senders;
  for (std::size_t me : {1U, 2U}) {
    senders.push_back(fork_child([&, me] {
      auto transport = DdsGateTransport::open(cell, controllers, me, settings, {});
      if (!transport) return 2;
      const int sent = testing::send_counting_updates(*transport.value(), static_cast<std::uint32_t>(me), UPDATES);
      // Reliable delivery goes on after the write returns: stay until the receiver is done.
      std::this_thread::sleep_for(std::chrono::seconds(3));
      return sent;
    }));
  }
  std::atomic<int> wakes{0};
  auto receiver = DdsGateTransport::open(cell, controllers, 0, settings, [&wakes] { ++wakes; });
  ASSERT_TRUE(receiver.ok()) << receiver.error().message;
  testing::expect_counting_updates_in_order(*receiver.value(), UPDATES);
  EXPECT_GT(wakes.load(), 0) << "the receiver's engine is woken when updates arrive";
  for (pid_t p : senders) EXPECT_EQ(wait_child(p), 0);
}

TEST(DdsGateTransport, AControllerKilledIsReportedLostByTheOthers) {
  const std::string cell = unique_cell("ddslost");
  const std::vector<std::string> controllers{"left", "right"};
  const DdsSettings settings = test_settings();
  const pid_t left = fork_child([&] {
    auto transport = DdsGateTransport::open(cell, controllers, 0, settings, {});
    if (!transport) return 2;
    for (int i = 0; i < 60000; ++i) {  // until killed (at most a minute)
      transport.value()->flush();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return 0;
  });
  auto right = DdsGateTransport::open(cell, controllers, 1, settings, {});
  ASSERT_TRUE(right.ok()) << right.error().message;
  const auto until = [&](auto done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!done() && std::chrono::steady_clock::now() < deadline) {
      right.value()->flush();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return done();
  };
  ASSERT_TRUE(until([&] { return right.value()->ready(0); })) << "left said it is ready";
  EXPECT_TRUE(right.value()->take_lost().empty());
  ::kill(left, SIGKILL);
  wait_child(left);
  std::vector<std::string> lost;
  ASSERT_TRUE(until([&] {
    for (auto& name : right.value()->take_lost()) lost.push_back(name);
    return !lost.empty();
  })) << "left's liveliness lapsed";
  EXPECT_EQ(lost, std::vector<std::string>{"left"});
}

/// Flushes `transport` until `done()` (asked once a pass) or a bounded wait ends; done()'s last answer.
template <typename Done>
bool flush_until(GateTransport& transport, Done done, std::chrono::seconds limit = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    if (done()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    transport.flush();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

/// Kills and reaps forked children still running when a test ends early (a failed ASSERT).
struct ChildrenGuard {
  std::vector<pid_t> pids;
  ~ChildrenGuard() {
    for (pid_t p : pids) {
      if (::kill(p, 0) == 0) {
        ::kill(p, SIGKILL);
        wait_child(p);
      }
    }
  }
};

/// Takes what waits for `transport`, adding it to `taken`.
void take_all(GateTransport& transport, std::uint64_t& taken) {
  for (GateUpdate u; transport.receive(u);) ++taken;
}

TEST(DdsGateTransport, TheCountsBalanceAcrossAControllerKilledAndStartedAgain) {
  const std::string cell = unique_cell("ddsrerun");
  const std::vector<std::string> controllers{"left", "right"};
  const DdsSettings settings = test_settings();
  constexpr std::uint32_t FIRST = 20;   // left's first run to right
  constexpr std::uint32_t SECOND = 7;   // left's second run to right
  constexpr std::uint32_t BACK = 5;     // right to left's second run
  // [0] the second run may start, [1] its sent, [2] its received, [3] it counted, [4] end, [5] it took, [6] counted
  testing::SharedWords words;
  // Both runs of left are forked before this process touches DDS (each a participant of its own).
  const pid_t first = fork_child([&] {
    auto transport = DdsGateTransport::open(cell, controllers, 0, settings, {});
    if (!transport) return 2;
    if (!flush_until(*transport.value(), [&] { return transport.value()->ready(1); })) return 3;
    for (std::uint32_t i = 0; i < FIRST; ++i) transport.value()->send(1, {i, 1});
    flush_until(*transport.value(), [] { return false; });  // until killed
    return 0;
  });
  const pid_t second = fork_child([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (words[0].load() == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    auto transport = DdsGateTransport::open(cell, controllers, 0, settings, {});
    if (!transport) return 2;
    GateTransport& t = *transport.value();
    if (!flush_until(t, [&] { return transport.value()->ready(1); })) return 3;
    for (std::uint32_t i = 0; i < SECOND; ++i) t.send(1, {i, 0});
    std::uint64_t taken = 0;
    // Counted, not taken: what right wrote to the first run may reach this one too (applied, never counted).
    const bool counted = flush_until(t, [&] {
      take_all(t, taken);
      words[5] = taken;
      words[6] = t.received();
      return t.received() == BACK;
    });
    if (!counted) return 4;
    words[1] = t.sent();
    words[2] = t.received();
    words[3] = 1;
    flush_until(t, [&] { return words[4].load() == 1; });  // reliable delivery goes on after a write returns
    return 0;
  });
  ChildrenGuard guard{{first, second}};
  auto opened = DdsGateTransport::open(cell, controllers, 1, settings, {});
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  DdsGateTransport& right = *opened.value();
  std::uint64_t taken = 0;
  ASSERT_TRUE(flush_until(right, [&] { take_all(right, taken); return taken == FIRST; })) << taken;
  // Written to the first run (once right has its `ready`, else they would wait and go to the second run), which
  // may take them or not: they die with it either way.
  ASSERT_TRUE(flush_until(right, [&] { return right.ready(0); })) << "left's first run ready";
  for (std::uint32_t i = 0; i < 3; ++i) right.send(0, {i, 1});
  right.flush();
  EXPECT_EQ(right.received(), FIRST);
  ::kill(first, SIGKILL);
  EXPECT_EQ(wait_child(first), 128 + SIGKILL);
  ASSERT_TRUE(flush_until(right, [&] { return !right.take_lost().empty(); })) << "left's first run lost";
  words[0] = 1;
  ASSERT_TRUE(flush_until(right, [&] { return right.ready(0); })) << "left's second run ready";
  taken = 0;
  ASSERT_TRUE(flush_until(right, [&] { take_all(right, taken); return taken == SECOND; })) << taken;
  for (std::uint32_t i = 0; i < BACK; ++i) right.send(0, {i, 1});
  ASSERT_TRUE(flush_until(right, [&] { return words[3].load() == 1; })) << "left's second run took right's updates: taken " << words[5].load() << " counted " << words[6].load();
  // Each side counts what passed between the runs up now: the sums balance, as the launcher's census asks.
  EXPECT_EQ(right.sent(), BACK);
  EXPECT_EQ(right.received(), SECOND);
  EXPECT_EQ(words[1].load(), SECOND);
  EXPECT_EQ(words[2].load(), BACK);
  EXPECT_EQ(right.sent() + words[1].load(), right.received() + words[2].load());
  words[4] = 1;
  EXPECT_EQ(wait_child(second), 0);
}

TEST(DdsGateTransport, TheDefaultConfigurationKeepsTrafficOnLoopbackAndTopicsNameTheCell) {
  const std::string& config = dds_loopback_config();
  EXPECT_NE(config.find(R"(<NetworkInterface name="lo"/>)"), std::string::npos) << config;
  EXPECT_NE(config.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos) << config;
  EXPECT_EQ(dds_gate_topic("carrying", "arm"), "cellnet/carrying/gates/arm");
  EXPECT_EQ(dds_alive_topic("carrying", "arm"), "cellnet/carrying/alive/arm");
  // DDS allows no '-' in a topic name; the escape keeps different cells apart.
  EXPECT_EQ(dds_gate_topic("cell-1", "left_arm"), "cellnet/cell_h1/gates/left__arm");
  EXPECT_NE(dds_topic_name_part("a-b"), dds_topic_name_part("a_hb"));
}

TEST(DdsGateTransport, AMissingConfigurationFileIsRefusedByName) {
  DdsSettings settings = test_settings();
  settings.config_file = "/nonexistent/dds.xml";
  auto refused = DdsGateTransport::open(unique_cell("ddsbad"), {"a", "b"}, 0, settings, {});
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("/nonexistent/dds.xml"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace cellnet::ipc
