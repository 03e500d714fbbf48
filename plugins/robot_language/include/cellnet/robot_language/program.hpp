// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Sequence programs of the robot language (plugins/robot_language/LANGUAGE.md): one statement a
/// line, robot-independent, read by the arm device and by `cellnet translate`.

#include <optional>
#include <string>
#include <vector>

#include "cellnet/robot_language/problem.hpp"

namespace cellnet::robot {

/// What a statement does.
enum class Op {
  MOVE,      ///< point to point to a position
  MOVES,     ///< straight line to a position
  MOVEC,     ///< circular arc through a via position to an end position
  APPRO,     ///< point to point to a distance above a position (along its z axis)
  APPROS,    ///< APPRO on a straight line
  DEPART,    ///< point to point up from where the tool is
  DEPARTS,   ///< DEPART on a straight line
  OPEN,      ///< open the hand
  CLOSE,     ///< close the hand
  GRASP,     ///< close on the object, raising the grip force until nothing slips
  RELEASE,   ///< move down until the held object touches, then open (release on contact)
  FRAME,     ///< define a task frame from other positions
  SPEED,     ///< speed of the following motions, in percent of the arm's limit
  DELAY,     ///< wait a number of seconds
  CONTINUE,  ///< following motions blend into the next one (do not stop at their end)
  STOP,      ///< following motions stop at their end (the default)
};

/// The statement keywords, in Op order.
const std::vector<std::string>& keywords();
/// The keyword of `op`.
const std::string& keyword(Op op);

/// One term of a frame expression: a named position or a literal transform.
struct Term {
  std::string name;                    ///< a position name; empty for a literal
  std::vector<double> literal;         ///< TRANS(x, y, z, roll, pitch, yaw) in mm and degrees
  bool inverse = false;                ///< INV(name): the inverse transform
  int column = 0;
};

/// The right-hand side of FRAME.
struct FrameExpr {
  enum class Kind { PRODUCT, THREE_POINTS } kind = Kind::PRODUCT;
  /// PRODUCT: terms multiplied left to right; THREE_POINTS: origin, a point on +x, a point in the xy plane.
  std::vector<Term> terms;
};

/// How MOVEC orients the tool.
enum class ArcOrientation { FIXED, CENTRE };

/// One statement of a sequence program.
struct Statement {
  Op op = Op::MOVE;
  int line = 0;
  int column = 0;
  std::vector<Term> positions;         ///< MOVE/MOVES/APPRO(S): 1; MOVEC: via and end
  std::optional<double> number;        ///< APPRO/DEPART distance, SPEED percent, DELAY s, GRASP force, RELEASE depth
  std::string frame_name;              ///< FRAME: the name defined
  FrameExpr frame;                     ///< FRAME: its definition
  ArcOrientation orientation = ArcOrientation::FIXED;  ///< MOVEC
};

/// A parsed program. `file` is the path as the user named it.
struct Program {
  std::string file;
  std::vector<Statement> statements;
};

/// A parse: the program when every line was understood, and every problem found.
struct ProgramParse {
  std::optional<Program> program;
  std::vector<Problem> problems;
  /// True when the program parsed.
  [[nodiscard]] bool ok() const { return program.has_value(); }
};

/// Parses program text; `file` names it in problems.
ProgramParse parse_program(const std::string& text, const std::string& file);
/// Reads and parses a program file.
ProgramParse load_program(const std::string& path);

/// Writes a program back in its canonical form (one statement a line; comments are not kept).
std::string to_text(const Program& program);

/// The position names a statement refers to (not those FRAME defines).
std::vector<const Term*> referenced_positions(const Statement& statement);

}  // namespace cellnet::robot
