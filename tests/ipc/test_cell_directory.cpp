// SPDX-License-Identifier: Apache-2.0
// The cells of this machine as their control sockets show them, and whether a segment's creator lives
// (`cellnet list`, issue 17).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "cellnet/ipc/cell_directory.hpp"
#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/names.hpp"
#include "process_helpers.hpp"

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::make_segment;
using testing::unique_segment;
using testing::wait_child;

bool found(const std::string& segment) {
  const auto all = find_cells();
  return std::any_of(all.begin(), all.end(), [&](const FoundCell& c) {
    return c.segment == segment && c.cell == segment.substr(8) && c.socket_path == control_socket_path(segment);
  });
}

TEST(CellDirectory, FindsACellByItsControlSocketAndSeesItsCreatorAlive) {
  const std::string segment = unique_segment("dir-alive");
  auto cell = make_segment(segment);
  auto server = ControlServer::start(control_socket_path(segment));
  ASSERT_TRUE(server.ok()) << server.error().message;
  EXPECT_TRUE(found(segment));
  EXPECT_EQ(creator_state(segment), CreatorState::ALIVE);
  server.value().reset();
  EXPECT_FALSE(found(segment));
}

TEST(CellDirectory, ACreatorThatDiedIsGoneAndSoIsOneWithoutSegment) {
  const std::string segment = unique_segment("dir-dead");
  const pid_t creator = fork_child([&] {
    SegmentOptions options;
    options.name = segment;
    auto created = CellSegment::create(options);
    if (!created.ok()) return 2;
    created->release_name();
    kill(getpid(), SIGKILL);  // dies holding the lock: the kernel drops it
    return 0;
  });
  ASSERT_EQ(wait_child(creator), 128 + SIGKILL);
  EXPECT_EQ(creator_state(segment), CreatorState::GONE);
  std::filesystem::remove(segment_path(segment));
  EXPECT_EQ(creator_state(segment), CreatorState::GONE);
}

TEST(CellDirectory, FilesThatNoCellCouldHaveMadeAreNotListed) {
  for (const auto& c : find_cells()) {
    EXPECT_EQ(segment_name(c.cell), c.segment) << c.cell;
    EXPECT_EQ(c.segment.rfind("cellnet.", 0), 0U) << c.segment;
  }
}

}  // namespace
}  // namespace cellnet::ipc
