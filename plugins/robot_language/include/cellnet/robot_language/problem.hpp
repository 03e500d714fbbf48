// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Mistakes in a sequence program or a position-data file, as values with file, line and column.

#include <string>
#include <vector>

#include "cellnet/base/diagnostic.hpp"

namespace cellnet::robot {

/// One thing wrong with a line, phrased for the user (where: file, 1-based line and column, 0 when unknown).
using Problem = base::Diagnostic;

/// Every problem of `problems`, one per line (`FILE:LINE:COL: message`), each ending in a newline.
std::string format(const std::vector<Problem>& problems);

}  // namespace cellnet::robot
