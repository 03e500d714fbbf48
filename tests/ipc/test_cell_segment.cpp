// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <memory>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::make_segment;
using testing::unique_segment;
using testing::wait_child;

/// Makes a segment in a child process that then dies without cleaning up: a stale segment.
void leave_stale_segment(const std::string& name, int variable_value = 0) {
  const pid_t creator = fork_child([&] {
    SegmentOptions options;
    options.name = name;
    auto created = CellSegment::create(options);
    if (!created.ok()) {
      return 2;
    }
    const int cell = created->layout().variables.define("mobile.location", 1, sizeof(int));
    created->layout().variables.set_holder(cell, engine_endpoint);
    (void)created->layout().variables.write(cell, engine_endpoint,
                                            std::as_bytes(std::span<const int, 1>(&variable_value, 1)));
    created->release_name();
    kill(getpid(), SIGKILL);  // die without destructors, like a crash
    return 0;
  });
  ASSERT_EQ(wait_child(creator), 128 + SIGKILL);
}

TEST(CellSegment, SegmentNameFollowsTheCellAndController) {
  EXPECT_EQ(segment_name("carry"), "cellnet.carry");
  EXPECT_EQ(segment_name("carry", "mobile"), "cellnet.carry.mobile");
  EXPECT_EQ(segment_name("carry.mobile"), "cellnet.carry.mobile");
  EXPECT_EQ(segment_name("carry.bad/name"), "");
  EXPECT_EQ(segment_name("bad/name"), "");
  EXPECT_EQ(segment_name(""), "");
  EXPECT_EQ(control_socket_path("cellnet.carry"), "/dev/shm/cellnet.carry.sock");
  EXPECT_EQ(segment_path("cellnet.carry"), "/dev/shm/cellnet.carry");
}

TEST(CellSegment, EndpointCountersSumTheDevicesDropsAndBothRingsRefusals) {
  const std::string name = unique_segment("counters");
  CellSegment segment = make_segment(name);
  EndpointChannel& sut = segment.layout().endpoints[2];
  sut.record.signals_dropped.store(2);
  sut.record.samples_dropped.store(1);
  // One frame of an unknown type in each direction, received (and refused) by its consumer.
  for (EndpointRing* ring : {&sut.to_engine, &sut.to_device}) {
    ASSERT_EQ(ring->try_push(42, message_layout_version, {}), PushStatus::OK);
    auto frame = std::make_unique<ReceivedFrame>();
    MessageDecoder decoder;
    Message message;
    EXPECT_EQ(receive(*ring, *frame, decoder, message), ReceiveStatus::EMPTY);
  }
  const EndpointCounters expected{2, 1, 0, 2};
  EXPECT_EQ(sut.counters(), expected);
  EndpointCounters cell;
  cell += sut.counters();
  cell += segment.layout().endpoints[0].counters();
  EXPECT_EQ(cell, expected);
}

TEST(CellSegment, CreatedSegmentHasModeSixHundredByDefault) {
  const std::string name = unique_segment("mode");
  CellSegment sut = make_segment(name);
  struct stat info {};
  ASSERT_EQ(stat(segment_path(name).c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600U);
  EXPECT_EQ(sut.layout().header.magic, segment_magic);
  EXPECT_EQ(sut.layout().header.creator_pid.load(), getpid());
  EXPECT_EQ(sut.origin(), SegmentOrigin::CREATED);
}

TEST(CellSegment, GroupModeFromConfigIsApplied) {
  const std::string name = unique_segment("groupmode");
  CellSegment sut = make_segment(name, 0660);
  struct stat info {};
  ASSERT_EQ(stat(segment_path(name).c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0660U);
}

TEST(CellSegment, AttachFromAnotherProcessSucceedsForTheSameBuild) {
  const std::string name = unique_segment("attach");
  CellSegment sut = make_segment(name);
  const pid_t child = fork_child([&] {
    auto attached = CellSegment::attach(name);
    return attached.ok() && attached->layout().header.creator_pid.load() == getppid() ? 0 : 1;
  });
  EXPECT_EQ(wait_child(child), 0);
}

TEST(CellSegment, WhatBeforeReadyPutsInIsThereForAProcessThatAttachesTheMomentItCan) {
  const std::string name = unique_segment("ready");
  // A child attaches as soon as the segment exists and is ready (as a split cell's part started on its own
  // does) and reports whether the variable was already defined then.
  const pid_t attacher = fork_child([&] {
    for (int i = 0; i < 5000; ++i) {
      auto attached = CellSegment::attach(name);
      if (attached.ok()) return attached->layout().variables.find("pose") >= 0 ? 0 : 3;
      usleep(1000);
    }
    return 2;
  });
  SegmentOptions options;
  options.name = name;
  options.before_ready = [](SegmentLayout& layout) {
    usleep(200'000);  // the child tries meanwhile: the segment exists but is not ready
    (void)layout.variables.define("pose", 0, 2 * sizeof(double));
  };
  auto created = CellSegment::create(options);
  ASSERT_TRUE(created.ok()) << created.error().message;
  EXPECT_EQ(wait_child(attacher), 0) << "2: never attached, 3: attached before the variable was defined";
}

TEST(CellSegment, AttachToAMissingSegmentReportsNoSuchCell) {
  auto sut = CellSegment::attach(unique_segment("missing"));
  ASSERT_FALSE(sut.ok());
  EXPECT_EQ(sut.error().code, ErrorCode::NO_SUCH_CELL);
}

TEST(CellSegment, AttachRefusesALayoutVersionMismatchAndNamesIt) {
  const std::string name = unique_segment("version");
  CellSegment creator = make_segment(name);
  creator.layout().header.layout_version = segment_layout_version + 98;
  const pid_t child = fork_child([&] {
    auto sut = CellSegment::attach(name);
    if (sut.ok() || sut.error().code != ErrorCode::MISMATCH) {
      return 1;
    }
    const std::string expected = "layout version " + std::to_string(segment_layout_version + 98);
    return sut.error().message.find(expected) != std::string::npos &&
                   sut.error().message.find("layout hash") == std::string::npos
               ? 0
               : 2;
  });
  EXPECT_EQ(wait_child(child), 0) << "1: not refused as MISMATCH, 2: message does not name the version alone";
}

TEST(CellSegment, AttachRefusesALayoutHashMismatchAndNamesIt) {
  const std::string name = unique_segment("hash");
  CellSegment creator = make_segment(name);
  creator.layout().header.layout_hash ^= 1;
  auto sut = CellSegment::attach(name);
  ASSERT_FALSE(sut.ok());
  EXPECT_EQ(sut.error().code, ErrorCode::MISMATCH);
  EXPECT_NE(sut.error().message.find("layout hash"), std::string::npos) << sut.error().message;
  EXPECT_EQ(sut.error().message.find("layout version"), std::string::npos) << sut.error().message;
}

TEST(CellSegment, AttachRefusesSomethingThatIsNotACellnetSegment) {
  const std::string name = unique_segment("magic");
  CellSegment creator = make_segment(name);
  creator.layout().header.magic = 0x1234;
  auto sut = CellSegment::attach(name);
  ASSERT_FALSE(sut.ok());
  EXPECT_NE(sut.error().message.find("not a cellnet segment"), std::string::npos) << sut.error().message;
}

TEST(CellSegment, CreateIsRefusedWhileALiveSupervisorOwnsTheSegment) {
  const std::string name = unique_segment("running");
  CellSegment owner = make_segment(name);
  const pid_t child = fork_child([&] {
    SegmentOptions options;
    options.name = name;
    auto sut = CellSegment::create(options);
    return !sut.ok() && sut.error().code == ErrorCode::ALREADY_RUNNING ? 0 : 1;
  });
  EXPECT_EQ(wait_child(child), 0);
}

TEST(CellSegment, StaleSegmentIsRecreatedWhenNotResuming) {
  const std::string name = unique_segment("stale");
  leave_stale_segment(name, 41);
  SegmentOptions options;
  options.name = name;
  auto sut = CellSegment::create(options);
  ASSERT_TRUE(sut.ok()) << sut.error().message;
  EXPECT_EQ(sut->origin(), SegmentOrigin::RECREATED);
  EXPECT_NE(sut->origin_note().find("stale"), std::string::npos) << sut->origin_note();
  EXPECT_EQ(sut->layout().header.generation.load(), 1U);
  EXPECT_EQ(sut->layout().variables.find("mobile.location"), -1) << "a recreated segment starts empty";
}

TEST(CellSegment, AttachRefusesAStaleSegment) {
  const std::string name = unique_segment("stale_attach");
  leave_stale_segment(name);
  auto sut = CellSegment::attach(name);
  ASSERT_FALSE(sut.ok());
  EXPECT_EQ(sut.error().code, ErrorCode::STALE);
  CellSegment::remove(name);
}

TEST(CellSegment, StaleSegmentIsTakenOverUnderANewGenerationWhenResuming) {
  const std::string name = unique_segment("resume");
  leave_stale_segment(name, 41);
  SegmentOptions options;
  options.name = name;
  options.resume = true;
  auto sut = CellSegment::create(options);
  ASSERT_TRUE(sut.ok()) << sut.error().message;
  EXPECT_EQ(sut->origin(), SegmentOrigin::RESUMED);
  EXPECT_EQ(sut->layout().header.generation.load(), 2U);
  EXPECT_EQ(sut->layout().header.creator_pid.load(), getpid());
  const int cell = sut->layout().variables.find("mobile.location");
  ASSERT_GE(cell, 0) << "variables survive a resume";
  int value = 0;
  sut->layout().variables.read(cell, std::as_writable_bytes(std::span<int, 1>(&value, 1)));
  EXPECT_EQ(value, 41);
  EXPECT_EQ(sut->layout().variables.holder(cell), no_endpoint) << "holders are set again by the engine";
}

TEST(CellSegment, ResumeOfAMismatchedStaleSegmentRecreatesItAndSaysWhy) {
  const std::string name = unique_segment("resume_mismatch");
  leave_stale_segment(name);
  {
    auto raw = CellSegment::create(SegmentOptions{name, "", 0600, true});
    ASSERT_TRUE(raw.ok());
    raw->layout().header.layout_version = 77;  // pretend an older build made it
    raw->release_name();
    // the destructor drops the creator lock: stale again
  }
  auto sut = CellSegment::create(SegmentOptions{name, "", 0600, true});
  ASSERT_TRUE(sut.ok()) << sut.error().message;
  EXPECT_EQ(sut->origin(), SegmentOrigin::RECREATED);
  EXPECT_NE(sut->origin_note().find("layout version 77"), std::string::npos) << sut->origin_note();
}

TEST(CellSegment, CreatorRemovesTheSegmentWhenDestroyed) {
  const std::string name = unique_segment("cleanup");
  { CellSegment sut = make_segment(name); }
  auto attached = CellSegment::attach(name);
  ASSERT_FALSE(attached.ok());
  EXPECT_EQ(attached.error().code, ErrorCode::NO_SUCH_CELL);
}

}  // namespace
}  // namespace cellnet::ipc
