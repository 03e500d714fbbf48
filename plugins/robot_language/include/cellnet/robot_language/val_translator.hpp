// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Translation of a sequence program to VAL II (Unimation's robot language, the paper's ref. 18).

#include <string>
#include <vector>

#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/program.hpp"

namespace cellnet::robot {

/// A translation: the VAL II program text, and the problems of statements VAL II cannot express.
struct ValTranslation {
  std::string text;
  std::vector<Problem> problems;
  /// True when every statement translated.
  [[nodiscard]] bool ok() const { return problems.empty(); }
};

/// Translates `program` into a VAL II program named `name` (`.PROGRAM name()` ... `.END`). With `positions`
/// (the program's position data), a position given in joint angles becomes the precision point `#name`,
/// defined at the program's start by `POINT #name = #PPOINT(j1, ..., j6)`; the others stay transformations
/// taught on the controller under their names.
ValTranslation to_val(const Program& program, const std::string& name, const PositionTable* positions = nullptr);

}  // namespace cellnet::robot
