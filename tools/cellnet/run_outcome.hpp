// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The one mapping between how a run ended (runtime::Outcome) and the exit codes of DESIGN.md.

#include "cellnet/runtime/outcome.hpp"

namespace cellnet::cli {

/// The exit code `cellnet run` and `cellnet device` end with.
int exit_code(runtime::Outcome outcome);

/// The outcome an exit code says (a split cell's part's, read by its launcher); an unknown code is a fault.
runtime::Outcome outcome_of(int exit_code);

}  // namespace cellnet::cli
