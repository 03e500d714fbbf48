// SPDX-License-Identifier: Apache-2.0
// JOURNAL_STREAM against fstat(2), as systemd.exec(5) describes it.
#include "supervisor/journal_stream.hpp"

#include <sys/stat.h>

#include <cinttypes>
#include <cstdio>

namespace cellnet::runtime::detail {

bool is_journal_stream(int fd, const char* journal_stream) {
  if (journal_stream == nullptr) return false;
  std::uintmax_t device = 0;
  std::uintmax_t inode = 0;
  char rest = 0;
  if (std::sscanf(journal_stream, "%" SCNuMAX ":%" SCNuMAX "%c", &device, &inode, &rest) != 2) return false;
  struct stat st {};
  if (::fstat(fd, &st) != 0) return false;
  return static_cast<std::uintmax_t>(st.st_dev) == device && static_cast<std::uintmax_t>(st.st_ino) == inode;
}

}  // namespace cellnet::runtime::detail
