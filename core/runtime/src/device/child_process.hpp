// SPDX-License-Identifier: Apache-2.0
#pragma once
// Child processes of a cell (device processes, a split cell's controllers): started with posix_spawn, reaped,
// stopped after a grace period, their exit status decoded in one place.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace cellnet::runtime::detail {

/// Starts `argv[0]` with `argv` as a child process (posix_spawn: nothing runs in the child between the fork and
/// the exec, so nothing allocates or takes a lock there). Returns its pid, or -1 with `error` saying why.
/// @note Any thread; does not wait for the child.
pid_t spawn_child(const std::vector<std::string>& argv, std::string& error);

/// The exit code a wait status stands for: the code of a child that exited, 128 + the signal that ended one.
int exit_code_of(int wait_status) noexcept;

/// The exit code of `pid` when it has ended (and is reaped now), nullopt while it runs.
/// @note Never blocks.
std::optional<int> try_reap(pid_t pid) noexcept;

/// Kills `pid` (SIGKILL) and reaps it; returns its exit code.
/// @note Blocks until the kernel has ended it (immediate for SIGKILL).
int kill_and_reap(pid_t pid) noexcept;

/// Waits up to `grace` for `pid` to end by itself (after a SIGTERM, say), then kills it; returns its exit code.
/// @note Blocks up to `grace`.
int reap_within(pid_t pid, std::chrono::milliseconds grace) noexcept;

}  // namespace cellnet::runtime::detail
