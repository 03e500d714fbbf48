// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Translation of a sequence program to VAL II (Unimation's robot language, the paper's ref. 18).

#include <string>
#include <vector>

#include "cellnet/robot_language/program.hpp"

namespace cellnet::robot {

/// A translation: the VAL II program text, and the problems of statements VAL II cannot express.
struct ValTranslation {
  std::string text;
  std::vector<Problem> problems;
  /// True when every statement translated.
  [[nodiscard]] bool ok() const { return problems.empty(); }
};

/// Translates `program` into a VAL II program named `name` (`.PROGRAM name()` ... `.END`).
ValTranslation to_val(const Program& program, const std::string& name);

}  // namespace cellnet::robot
