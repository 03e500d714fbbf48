// SPDX-License-Identifier: Apache-2.0
// The device fleet alone: a private segment, real child processes and a device attached from a test thread.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <filesystem>
#include <sstream>
#include <thread>

#include "cellnet/ipc/names.hpp"
#include "device/child_process.hpp"
#include "supervisor/device_fleet.hpp"
#include "test_paths.hpp"
#include "unique_cell.hpp"

namespace cellnet::runtime::detail {
namespace {

/// An executable shell script in the test's scratch folder.
std::string script(const std::string& name, const std::string& body) {
  const auto path = test::write_file(test::scratch_dir(), name, "#!/bin/sh\n" + body + "\n");
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

/// A fleet of one device `arm` on endpoint 0 of a private segment.
class DeviceFleetTest : public ::testing::Test {
 protected:
  DeviceFleetTest() {
    auto created = ipc::CellSegment::create({ipc::segment_name(cell), cell, 0600, false});
    EXPECT_TRUE(created) << created.error().message;
    segment = std::make_unique<ipc::CellSegment>(std::move(created.value()));
  }

  /// What the fleet logged so far.
  std::string logged() const {
    log.wait_written();
    return out.str();
  }

  std::unique_ptr<DeviceFleet> fleet(DeviceMode mode, const std::string& program,
                                     std::chrono::milliseconds heartbeat = std::chrono::milliseconds(1000)) {
    std::vector<DeviceSlot> slots(1);
    slots[0].name = "arm";
    slots[0].mode = mode;
    slots[0].plugin = "libarm.so";
    return std::make_unique<DeviceFleet>(*segment, std::move(slots), program, cell, heartbeat, false, log,
                                         err, trace, "cell.yaml");
  }

  std::string cell = test::unique_cell("fleet");
  std::unique_ptr<ipc::CellSegment> segment;
  std::ostringstream out;
  std::ostringstream err;
  CellClock clock{1.0};
  CellLog log{out, clock, LogLevel::INFO};
  CellTrace trace{nullptr, "cell"};
};

TEST(ChildProcess, ExitCodeOfAChildIsReapedOnceItEnds) {
  std::string error;
  const pid_t pid = spawn_child({"/bin/sh", "-c", "exit 7"}, error);
  ASSERT_GT(pid, 0) << error;
  EXPECT_EQ(reap_within(pid, std::chrono::milliseconds(5000)), 7);
}

TEST(ChildProcess, ChildThatOutlivesItsGraceIsKilled) {
  std::string error;
  const pid_t pid = spawn_child({"/bin/sleep", "30"}, error);
  ASSERT_GT(pid, 0) << error;
  EXPECT_FALSE(try_reap(pid).has_value());
  EXPECT_EQ(reap_within(pid, std::chrono::milliseconds(50)), 128 + SIGKILL);
}

TEST(ChildProcess, ProgramThatCannotStartIsRefusedWithTheReason) {
  std::string error;
  EXPECT_EQ(spawn_child({"/nonexistent/cellnet"}, error), -1);
  EXPECT_NE(error.find("cannot start /nonexistent/cellnet"), std::string::npos) << error;
}

TEST_F(DeviceFleetTest, ProcessThatExitsBeforeAttachingStopsTheStartWithItsStatus) {
  auto sut = fleet(DeviceMode::PROCESS, script("device", "exit 3"));
  EXPECT_FALSE(sut->start([](ipc::EndpointId) {}, [] {}));
  EXPECT_NE(err.str().find("device 'arm': its process exited before attaching (status 3)"), std::string::npos)
      << err.str();
  EXPECT_NE(logged().find("device arm started as process"), std::string::npos) << logged();
}

TEST_F(DeviceFleetTest, DeviceThatStopsBeatingIsLostAndCounted) {
  auto sut = fleet(DeviceMode::IN_PROCESS, "", std::chrono::milliseconds(100));
  std::atomic<bool> beating{true};
  std::thread device([&] {
    auto handle = ipc::EndpointHandle::attach(*segment, 0, "arm", std::chrono::milliseconds(5000));
    ASSERT_TRUE(handle) << handle.error().message;
    while (beating.load()) {
      handle.value().beat();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    // Hung: attached, but silent until the test has seen it lost.
    while (!beating.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  });
  std::vector<ipc::EndpointId> attached;
  ASSERT_TRUE(sut->start([&](ipc::EndpointId e) { attached.push_back(e); }, [] {})) << err.str();
  EXPECT_EQ(attached, std::vector<ipc::EndpointId>{0});
  EXPECT_TRUE(sut->attached(0));
  beating.store(false);
  std::vector<ipc::PeerEvent> events;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (events.empty() && std::chrono::steady_clock::now() < deadline) {
    events = sut->poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  beating.store(true);
  device.join();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, ipc::PeerEventKind::LOST);
  EXPECT_EQ(sut->lost(), 1U);
  EXPECT_NE(logged().find("device arm lost"), std::string::npos) << logged();
}

}  // namespace
}  // namespace cellnet::runtime::detail
