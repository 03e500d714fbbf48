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
