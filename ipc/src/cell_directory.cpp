// SPDX-License-Identifier: Apache-2.0
#include "cellnet/ipc/cell_directory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>

#include "cellnet/ipc/endpoint.hpp"
#include "cellnet/ipc/names.hpp"

namespace cellnet::ipc {

std::vector<FoundCell> find_cells() {
  constexpr std::string_view prefix = "cellnet.";
  constexpr std::string_view suffix = ".sock";
  std::vector<FoundCell> found;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(std::string(shm_directory), ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string file = it->path().filename().string();
    if (file.size() <= prefix.size() + suffix.size() || file.rfind(prefix, 0) != 0 ||
        file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string segment = file.substr(0, file.size() - suffix.size());
    const std::string cell = segment.substr(prefix.size());
    // Only names a cell could have made (segment_name() refuses the rest); anything else is not ours.
    if (segment_name(cell) != segment) continue;
    found.push_back({cell, segment, control_socket_path(segment)});
  }
  std::sort(found.begin(), found.end(), [](const FoundCell& a, const FoundCell& b) { return a.cell < b.cell; });
  return found;
}

CreatorState creator_state(std::string_view segment) {
  const std::string path = segment_path(segment);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT ? CreatorState::GONE : CreatorState::UNKNOWN;
  const bool held = lock_holder(fd, creator_lock_byte) != 0;
  ::close(fd);
  return held ? CreatorState::ALIVE : CreatorState::GONE;
}

}  // namespace cellnet::ipc
