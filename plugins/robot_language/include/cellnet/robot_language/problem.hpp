#pragma once
/// @file Mistakes in a sequence program or a position-data file, as values with file, line and column.

#include <string>
#include <vector>

namespace cellnet::robot {

/// One thing wrong with a line, phrased for the user; line and column are 1-based (0 when unknown).
struct Problem {
  std::string file;
  int line = 0;
  int column = 0;
  std::string message;
};

/// `FILE:LINE:COL: message` (line and column left out when unknown).
std::string format(const Problem& problem);

/// Every problem of `problems`, one per line, each ending in a newline.
std::string format(const std::vector<Problem>& problems);

}  // namespace cellnet::robot
