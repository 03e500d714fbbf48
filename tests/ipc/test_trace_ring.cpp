// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/trace_ring.hpp"
#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::make_segment;
using testing::scaled;
using testing::unique_segment;
using testing::wait_child;

TraceEvent event_number(std::uint64_t n) {
  TraceEvent event;
  event.kind = 1;
  event.values[0] = n;
  event.values[4] = ~n;
  return event;
}

TEST(TraceRing, ReaderReadsEveryEventWhenItKeepsUp) {
  auto ring = std::make_unique<TraceRing<64>>();
  TraceReader<64> sut(*ring);
  TraceEvent event;
  for (std::uint64_t n = 0; n < 1000; ++n) {
    ring->write(event_number(n));
    ASSERT_EQ(sut.try_read(event), TraceReadStatus::OK);
    ASSERT_EQ(event.values[0], n);
  }
  EXPECT_EQ(sut.try_read(event), TraceReadStatus::EMPTY);
  EXPECT_EQ(sut.lost(), 0U);
}

TEST(TraceRing, LateReaderFromTheBeginningCountsOverwrittenEventsExactly) {
  auto ring = std::make_unique<TraceRing<64>>();
  for (std::uint64_t n = 0; n < 1000; ++n) {
    ring->write(event_number(n));
  }
  TraceReader<64> sut(*ring, TraceReader<64>::Start::BEGINNING);
  TraceEvent event;
  std::uint64_t expected = 1000 - 64;
  while (sut.try_read(event) == TraceReadStatus::OK) {
    ASSERT_EQ(event.values[0], expected++);
  }
  EXPECT_EQ(sut.lost(), 1000U - 64U);
  EXPECT_EQ(sut.read(), 64U);
}

TEST(TraceRing, LaggingReaderCountsEveryEventItMissed) {
  auto ring = std::make_unique<TraceRing<64>>();
  TraceReader<64> sut(*ring);
  TraceEvent event;
  std::uint64_t written = 0;
  for (int round = 0; round < 50; ++round) {
    const std::uint64_t burst = 10 + static_cast<std::uint64_t>(round) * 7;  // some bursts lap the reader
    for (std::uint64_t i = 0; i < burst; ++i) {
      ring->write(event_number(written++));
    }
    for (int i = 0; i < 20 && sut.try_read(event) == TraceReadStatus::OK; ++i) {
      ASSERT_EQ(event.values[0], sut.next() - 1);
    }
  }
  while (sut.try_read(event) == TraceReadStatus::OK) {
  }
  EXPECT_GT(sut.lost(), 0U);
  EXPECT_EQ(sut.read() + sut.lost(), written);
}

TEST(TraceRing, ReaderStartingNowSeesOnlyNewEvents) {
  auto ring = std::make_unique<TraceRing<64>>();
  ring->write(event_number(0));
  TraceReader<64> sut(*ring, TraceReader<64>::Start::NOW);
  TraceEvent event;
  EXPECT_EQ(sut.try_read(event), TraceReadStatus::EMPTY);
  ring->write(event_number(1));
  ASSERT_EQ(sut.try_read(event), TraceReadStatus::OK);
  EXPECT_EQ(event.values[0], 1U);
}

TEST(TraceRing, ARingResetToFewerSlotsKeepsOnlyThatManyEvents) {
  auto ring = std::make_unique<TraceRing<256>>();
  ring->reset(64);
  EXPECT_EQ(ring->capacity(), 64U);
  for (std::uint64_t n = 0; n < 1000; ++n) {
    ring->write(event_number(n));
  }
  TraceReader<256> sut(*ring, TraceReader<256>::Start::BEGINNING);
  TraceEvent event;
  std::uint64_t expected = 1000 - 64;
  while (sut.try_read(event) == TraceReadStatus::OK) {
    ASSERT_EQ(event.values[0], expected++);
  }
  EXPECT_EQ(sut.read(), 64U);
  EXPECT_EQ(sut.lost(), 1000U - 64U);
}

TEST(TraceRing, ACapacityThatIsNoPowerOfTwoOrTooLargeKeepsTheMost) {
  auto ring = std::make_unique<TraceRing<256>>();
  ring->reset(100);
  EXPECT_EQ(ring->capacity(), 256U);
  ring->reset(512);
  EXPECT_EQ(ring->capacity(), 256U);
}

// A read-only reader in another process, slower than the writer: read + lost = written, and every event it
// reads is whole (never torn) and in order.
TEST(TraceRing, ReadOnlyReaderInAnotherProcessCountsLostEventsExactly) {
  const std::string name = unique_segment("trace");
  CellSegment segment = make_segment(name);
  CellTraceRing& ring = segment.layout().trace;
  const std::uint64_t total = scaled(2'000'000);
  testing::SharedWords shared;  // [0]: the writer has finished
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t reader = fork_child([&] {
    close(pipe_fds[1]);
    auto attached = CellSegment::attach(name, SegmentAccess::READ_ONLY);
    if (!attached.ok()) {
      return 2;
    }
    const CellSegment& mapped = attached.value();
    CellTraceReader sut(mapped.layout().trace, CellTraceReader::Start::BEGINNING);
    char go = 0;
    if (read(pipe_fds[0], &go, 1) != 1) {
      return 3;
    }
    TraceEvent event;
    std::uint64_t last = 0;
    bool first = true;
    for (;;) {
      const bool done = shared[0].load(std::memory_order_acquire) != 0;
      if (sut.try_read(event) == TraceReadStatus::OK) {
        if (event.values[0] != sut.next() - 1 || event.values[4] != ~event.values[0]) {
          return 4;  // torn or misnumbered
        }
        if (!first && event.values[0] <= last) {
          return 5;
        }
        first = false;
        last = event.values[0];
        if ((sut.read() & 255) == 0) {
          std::this_thread::sleep_for(std::chrono::microseconds(200));  // lag behind
        }
      } else if (done) {
        break;
      }
    }
    const bool exact = sut.read() + sut.lost() == total && sut.lost() > 0;
    return exact ? 0 : 6;
  });
  close(pipe_fds[0]);
  ASSERT_EQ(write(pipe_fds[1], "g", 1), 1);
  for (std::uint64_t n = 0; n < total; ++n) {
    ring.write(event_number(n));
  }
  shared[0].store(1, std::memory_order_release);
  close(pipe_fds[1]);
  EXPECT_EQ(wait_child(reader), 0) << "4 torn, 5 out of order, 6 read + lost != written";
  EXPECT_EQ(ring.written(), total);
}

}  // namespace
}  // namespace cellnet::ipc
