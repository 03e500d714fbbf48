// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The `cellnet device` program: one device plugin hosted in its own process.

#include <iosfwd>
#include <string>

#include "cellnet/runtime/outcome.hpp"

namespace cellnet::runtime {

/// What `cellnet device` was asked.
struct DeviceOptions {
  std::string cell;
  std::string name;
  std::string plugin;  ///< empty: the cell configuration's; a path must lie in the cell's plugin directories
};

/// Hosts one device of a running cell in this process until the cell stops it or goes away; it outlives a
/// crashed supervisor (stopping its motion once the supervisor is silent beyond the heartbeat limit) and
/// re-attaches to the one that resumes the cell. Returns OK after an orderly stop, REFUSED when the plugin is
/// refused, USAGE for a name that is no cell name, FAULT when it could not attach, NO_CELL when no such cell
/// runs.
Outcome run_device(const DeviceOptions& options, std::ostream& err);

/// Asks a running `run_device` to stop (from a signal handler).
void request_device_stop() noexcept;

}  // namespace cellnet::runtime
