// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The names of a cell's shared objects: its segment, where that lies, and the control socket beside it.
///
/// The segment of cell C is `cellnet.C`, of controller K of a split cell `cellnet.C.K`. Segments are POSIX
/// shared memory objects, which Linux keeps in shm_directory: the segment is made through Boost.Interprocess,
/// which hides that path, but the liveness locks open the file by path and the control socket lies beside it.

#include <string>
#include <string_view>

namespace cellnet::ipc {

/// Where POSIX shared memory objects appear as files (Linux), with its trailing slash.
inline constexpr std::string_view shm_directory = "/dev/shm/";

/// The segment name of a cell (and of one controller of a split cell, also written `CELL.CONTROLLER` as
/// `cell`); empty when a name has characters outside [A-Za-z0-9_-] or is empty.
std::string segment_name(std::string_view cell, std::string_view controller = {});

/// The file of a segment: /dev/shm/<segment>.
std::string segment_path(std::string_view segment);

/// The control socket path beside a segment: /dev/shm/<segment>.sock.
std::string control_socket_path(std::string_view segment);

}  // namespace cellnet::ipc
