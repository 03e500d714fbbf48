// SPDX-License-Identifier: Apache-2.0
// JOURNAL_STREAM against a file descriptor: the cell logs to the journal natively only when stdout is the stream
// systemd named.
#include "supervisor/journal_stream.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>

namespace cellnet::runtime::detail {
namespace {

std::string identity_of(int fd) {
  struct stat st {};
  EXPECT_EQ(::fstat(fd, &st), 0);
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

TEST(JournalStream, DescriptorNamedByJournalStreamIsTheJournal) {
  const int fd = ::open("/dev/null", O_WRONLY);
  ASSERT_GE(fd, 0);
  EXPECT_TRUE(is_journal_stream(fd, identity_of(fd).c_str()));
  ::close(fd);
}

TEST(JournalStream, AnotherFileIsNotTheJournal) {
  const int null_fd = ::open("/dev/null", O_WRONLY);
  const int zero_fd = ::open("/dev/zero", O_RDONLY);
  ASSERT_GE(null_fd, 0);
  ASSERT_GE(zero_fd, 0);
  EXPECT_FALSE(is_journal_stream(zero_fd, identity_of(null_fd).c_str()));
  ::close(null_fd);
  ::close(zero_fd);
}

TEST(JournalStream, UnsetOrMalformedVariableIsNotTheJournal) {
  const int fd = ::open("/dev/null", O_WRONLY);
  ASSERT_GE(fd, 0);
  EXPECT_FALSE(is_journal_stream(fd, nullptr));
  EXPECT_FALSE(is_journal_stream(fd, ""));
  EXPECT_FALSE(is_journal_stream(fd, "journal"));
  EXPECT_FALSE(is_journal_stream(fd, (identity_of(fd) + "x").c_str()));
  ::close(fd);
}

}  // namespace
}  // namespace cellnet::runtime::detail
