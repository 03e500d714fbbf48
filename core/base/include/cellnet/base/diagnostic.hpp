// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Errors a user can cause in an input file, as values with file, line and column.

#include <string>
#include <vector>

namespace cellnet::base {

/// Where something was written: file as the user named it, 1-based line and column (0 when unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// One thing wrong with an input, already phrased for the user.
struct Diagnostic {
  SourceLocation where;
  std::string message;
};

/// Formats as `FILE:LINE:COL: message` (the line and column are left out when unknown).
std::string format(const Diagnostic& diagnostic);

/// Every problem found in one pass, so that a user sees all of them at once.
class Diagnostics {
 public:
  /// Records one problem.
  void error(SourceLocation where, std::string message);
  /// Appends another list.
  void append(const Diagnostics& other);
  /// True when nothing was recorded.
  [[nodiscard]] bool ok() const { return items_.empty(); }
  /// The problems in the order they were found.
  [[nodiscard]] const std::vector<Diagnostic>& items() const { return items_; }
  /// All problems formatted one per line, each ending in a newline.
  [[nodiscard]] std::string to_string() const;

 private:
  std::vector<Diagnostic> items_;
};

}  // namespace cellnet::base
