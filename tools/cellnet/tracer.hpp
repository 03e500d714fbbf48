// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet trace`: follows a running cell's trace ring from outside, through a read-only mapping.

#include <ostream>
#include <string>
#include <vector>

namespace cellnet::cli {

/// What the tracer was asked.
struct TraceOptions {
  std::string cell;
  bool json = false;
  std::string record;  ///< record file, empty for none
  std::string chrome;  ///< Chrome trace-event file, empty for none
  std::string device;  ///< display filter
  std::string place;   ///< display filter
  std::vector<std::string> breaks;  ///< transitions to hold the engine before
};

/// Streams the cell's events to `out` until the cell stops or the tracer is interrupted (SIGINT, SIGTERM);
/// notes (lost events, breakpoints, the end) go to `err`. Returns 0, 1 (a breakpoint refused, a file not
/// writable), 3 (the segment could not be read), or 5 (no such cell).
int run_tracer(const TraceOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cellnet::cli
