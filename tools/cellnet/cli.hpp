// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The `cellnet` command line: parses argv, runs one subcommand, returns the exit code of DESIGN.md.

namespace cellnet::cli {

/// Exit codes shared by every subcommand (DESIGN.md "Command line").
enum ExitCode : int {
  OK = 0,
  REFUSED = 1,       ///< the input was refused; the message names file, line and problem
  USAGE = 2,         ///< bad command line
  RUNTIME_FAULT = 3, ///< unhandled alarm, lost device
  REQUIREMENT = 4,   ///< a property named with --require does not hold
  NO_CELL = 5,       ///< no running cell of that name
};

/// Runs the command line; prints to stdout/stderr; returns an ExitCode.
int run(int argc, char** argv);

}  // namespace cellnet::cli
