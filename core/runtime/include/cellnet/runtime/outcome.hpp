// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file How a run ended, as the runtime says it. tools/cellnet alone turns an outcome into an exit code
/// (DESIGN.md "Command line"), and reads a split cell part's exit status back into one.

#include <functional>

namespace cellnet::runtime {

/// How `cellnet run` (a cell, a split cell or one controller's part of it) or `cellnet device` ended.
enum class Outcome {
  OK,       ///< stopped in order (on request, or idle with --until-idle), every alarm handled
  REFUSED,  ///< an input was refused (configuration, net, plugin); the reasons went to err with FILE:LINE:COL
  USAGE,    ///< asked for what does not exist: a controller the net lacks, a name that is no cell name
  FAULT,    ///< an unhandled alarm, a device lost or never attached, the journal failing
  NO_CELL,  ///< `cellnet device`: no such cell runs
};

/// How a split cell's launcher reads a part's outcome from the exit status of its `cellnet run --part`
/// process.
using ExitStatusReader = std::function<Outcome(int exit_status)>;

/// A split cell's outcome from its parts': a fault anywhere is a fault (a part that could not run counts as
/// one), else a refusal anywhere is a refusal, else OK.
Outcome worse(Outcome a, Outcome b);

}  // namespace cellnet::runtime
