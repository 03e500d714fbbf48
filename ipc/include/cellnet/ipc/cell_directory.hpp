// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The cells of this machine, as their control sockets in shm_directory show them (`cellnet list`), and
/// whether the process that made a cell's segment still lives.

#include <string>
#include <string_view>
#include <vector>

namespace cellnet::ipc {

/// Whether a segment's creator lives, judged by its liveness lock (cell_segment.hpp), never by a pid.
enum class CreatorState {
  ALIVE,    ///< a process holds the creator lock
  GONE,     ///< no segment file, or nobody holds its lock: the creator died or ended
  UNKNOWN,  ///< the segment file cannot be opened here (another user's cell)
};

/// One control socket found beside a segment.
struct FoundCell {
  std::string cell;         ///< as commands name it: CELL, or CELL.CONTROLLER for one controller of a split cell
  std::string segment;      ///< cellnet.CELL[.CONTROLLER]
  std::string socket_path;  ///< /dev/shm/cellnet.CELL[.CONTROLLER].sock
};

/// Every cellnet control socket in shm_directory, sorted by cell name.
/// @note Any thread; reads one directory.
std::vector<FoundCell> find_cells();

/// Whether the creator of a segment still lives.
/// @note Any thread; two system calls; never blocks, takes no lock.
CreatorState creator_state(std::string_view segment);

}  // namespace cellnet::ipc
