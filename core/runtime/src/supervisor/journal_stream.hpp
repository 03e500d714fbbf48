// SPDX-License-Identifier: Apache-2.0
#pragma once
// Whether a file descriptor is systemd's journal stream: a service's stdout, when systemd connects it to the
// journal, is named by JOURNAL_STREAM ("DEVICE:INODE"), so a program can log natively, with each line's level.

namespace cellnet::runtime::detail {

/// True when `fd` is the stream JOURNAL_STREAM names (`journal_stream`: its value, or null when unset).
bool is_journal_stream(int fd, const char* journal_stream);

}  // namespace cellnet::runtime::detail
