// SPDX-License-Identifier: Apache-2.0
// Sequence program -> VAL II. One statement maps to one VAL II instruction where VAL II has one; the
// mapping table is in plugins/robot_language/LANGUAGE.md.
#include "cellnet/robot_language/val_translator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "cellnet/robot_language/position_data.hpp"

namespace cellnet::robot {

namespace {

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// VAL II names are letters, digits and periods.
std::string val_name(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    if (c == '_') c = '.';
  }
  return out;
}

// VAL II's TRANS(x, y, z, o, a, t): orientation as Z-Y-Z Euler angles O, A, T.
std::string val_trans(const std::vector<double>& v) {
  const Eigen::Matrix3d r = pose(0, 0, 0, v[3], v[4], v[5]).rotation();
  const double a = std::acos(std::clamp(r(2, 2), -1.0, 1.0));
  double o = 0;
  double t = 0;
  if (std::abs(std::sin(a)) > 1e-9) {
    o = std::atan2(r(1, 2), r(0, 2));
    t = std::atan2(r(2, 1), -r(2, 0));
  } else {
    o = std::atan2(r(1, 0), r(0, 0));
  }
  const double deg = 180.0 / M_PI;
  auto round = [](double x) { return std::abs(x) < 5e-10 ? 0.0 : std::round(x * 1e6) / 1e6; };
  return "TRANS(" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + ", " + num(round(o * deg)) + ", " +
         num(round(a * deg)) + ", " + num(round(t * deg)) + ")";
}

std::string val_term(const Term& term) {
  if (!term.literal.empty()) return val_trans(term.literal);
  return term.inverse ? "INVERSE(" + val_name(term.name) + ")" : val_name(term.name);
}

// The precision points of `positions` a program's statements name, in order of first use.
class PrecisionPoints {
 public:
  explicit PrecisionPoints(const PositionTable* positions) : positions_(positions) {}
  /// VAL II's name for the motion target `term`: `#name` for a precision point, which it remembers.
  std::string target(const Term& term) {
    const JointPosition* point = find(term);
    if (point == nullptr) return val_name(term.name);
    if (std::find(used_.begin(), used_.end(), point) == used_.end()) used_.push_back(point);
    return "#" + val_name(term.name);
  }
  /// The precision point `term` names, or nullptr.
  [[nodiscard]] const JointPosition* find(const Term& term) const {
    return positions_ != nullptr && term.literal.empty() ? positions_->joints(term.name) : nullptr;
  }
  /// `POINT #name = #PPOINT(j1, ..., j6)` for each precision point used.
  [[nodiscard]] std::string definitions() const {
    std::string out;
    for (const JointPosition* point : used_) {
      out += "    POINT #" + val_name(point->name) + " = #PPOINT(";
      for (std::size_t i = 0; i < point->angles_deg.size(); ++i) out += (i ? ", " : "") + num(point->angles_deg[i]);
      out += ")\n";
    }
    return out;
  }

 private:
  const PositionTable* positions_;
  std::vector<const JointPosition*> used_;
};

}  // namespace

ValTranslation to_val(const Program& program, const std::string& name, const PositionTable* positions) {
  ValTranslation out;
  std::string body;
  PrecisionPoints points(positions);
  auto line = [&](const std::string& text) { body += "    " + text + "\n"; };
  for (const auto& s : program.statements) {
    const std::string p = s.positions.empty() ? "" : points.target(s.positions[0]);
    switch (s.op) {
      case Op::MOVE:
      case Op::MOVES:
        line(keyword(s.op) + " " + p);
        break;
      case Op::APPRO:
      case Op::APPROS:
        line(keyword(s.op) + " " + p + ", " + num(*s.number));
        break;
      case Op::DEPART:
      case Op::DEPARTS:
        line(keyword(s.op) + " " + num(*s.number));
        break;
      case Op::OPEN:
        line("OPENI");
        break;
      case Op::CLOSE:
        line("CLOSEI");
        break;
      case Op::GRASP:
        if (s.number) line("; GRASP " + num(*s.number) + " N: VAL II's hand closes with its own fixed force");
        line("CLOSEI");
        break;
      case Op::RELEASE:
        line("; RELEASE" + (s.number ? " " + num(*s.number) : std::string()) +
             " (move down until contact, then open): VAL II has no contact sensing; the hand opens where it "
             "is");
        line("OPENI");
        break;
      case Op::SPEED:
        line("SPEED " + num(*s.number));
        break;
      case Op::DELAY:
        line("DELAY " + num(*s.number));
        break;
      case Op::CONTINUE:
        line("ENABLE CP");
        break;
      case Op::STOP:
        line("DISABLE CP");
        break;
      case Op::FRAME: {
        for (const auto& term : s.frame.terms) {
          if (points.find(term) == nullptr) continue;
          out.problems.push_back({{program.file, s.line, term.column},
                                  "'" + term.name + "' is given in joint angles (a VAL II precision point): a frame "
                                  "is made of transformations; teach it in x y z roll pitch yaw"});
        }
        std::string rhs;
        if (s.frame.kind == FrameExpr::Kind::THREE_POINTS) {
          const auto& t = s.frame.terms;
          rhs = "FRAME(" + val_name(t[0].name) + ", " + val_name(t[1].name) + ", " + val_name(t[2].name) +
                ", " + val_name(t[0].name) + ")";
        } else {
          for (std::size_t i = 0; i < s.frame.terms.size(); ++i)
            rhs += (i ? ":" : "") + val_term(s.frame.terms[i]);
        }
        line("SET " + val_name(s.frame_name) + " = " + rhs);
        break;
      }
      case Op::MOVEC:
        out.problems.push_back(
            {{program.file, s.line, s.column},
             "MOVEC has no VAL II equivalent (VAL II moves only point to point or straight); "
             "split the arc into MOVES segments"});
        break;
    }
  }
  out.text = ".PROGRAM " + val_name(name) + "()\n    ; translated by cellnet translate from " + program.file +
             "\n    ; positions are taught on the controller under the same names ('_' becomes '.')\n" +
             points.definitions() + body + ".END\n";
  return out;
}

}  // namespace cellnet::robot
