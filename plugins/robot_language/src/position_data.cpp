// SPDX-License-Identifier: Apache-2.0
// Position data: taught positions read from a file, resolved through the frames they are relative to.
#include "cellnet/robot_language/position_data.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "cellnet/base/suggest.hpp"
#include "line_scanner.hpp"

namespace cellnet::robot {

namespace {
constexpr double DEG = M_PI / 180.0;
// Frames nest a few levels in practice; a deeper chain is a loop.
constexpr int MAX_FRAME_DEPTH = 32;
}  // namespace

Eigen::Isometry3d pose(double x, double y, double z, double roll_deg, double pitch_deg, double yaw_deg) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  t.rotate(Eigen::AngleAxisd(yaw_deg * DEG, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(pitch_deg * DEG, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(roll_deg * DEG, Eigen::Vector3d::UnitX()));
  return t;
}

std::vector<double> pose_numbers(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix3d r = transform.rotation();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double roll = std::atan2(r(2, 1), r(2, 2));
  double yaw = std::atan2(r(1, 0), r(0, 0));
  if (std::abs(std::cos(pitch)) < 1e-9) {  // gimbal lock: put the whole turn into yaw
    roll = 0;
    yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  const Eigen::Vector3d p = transform.translation();
  return {p.x(), p.y(), p.z(), roll / DEG, pitch / DEG, yaw / DEG};
}

void PositionTable::set(const std::string& name, const Eigen::Isometry3d& in_base) {
  in_base_[name] = in_base;
}

void PositionTable::teach(TaughtPosition position) {
  const std::string name = position.name;
  in_base_.erase(name);
  joint_positions_.erase(name);
  taught_[name] = std::move(position);
}

void PositionTable::teach_joints(JointPosition position) {
  const std::string name = position.name;
  in_base_.erase(name);
  taught_.erase(name);
  joint_positions_[name] = std::move(position);
}

const JointPosition* PositionTable::joints(const std::string& name) const {
  const auto it = joint_positions_.find(name);
  return it == joint_positions_.end() ? nullptr : &it->second;
}

bool PositionTable::has(const std::string& name) const {
  return in_base_.count(name) || taught_.count(name) || joint_positions_.count(name);
}

std::vector<std::string> PositionTable::names() const {
  std::set<std::string> all;
  for (const auto& [n, _] : taught_) all.insert(n);
  for (const auto& [n, _] : joint_positions_) all.insert(n);
  for (const auto& [n, _] : in_base_) all.insert(n);
  return {all.begin(), all.end()};
}

std::optional<Eigen::Isometry3d> PositionTable::resolve(const std::string& name, std::string& error) const {
  auto out = resolve_depth(name, 0, error);
  if (!out && error.find("relative to itself") != std::string::npos) {
    error = "position '" + name + "' is relative to itself through its frames";
  }
  return out;
}

std::optional<Eigen::Isometry3d> PositionTable::resolve_depth(const std::string& name, int depth,
                                                              std::string& error) const {
  if (depth > MAX_FRAME_DEPTH) {
    error = "position '" + name + "' is relative to itself through its frames";
    return std::nullopt;
  }
  if (auto it = in_base_.find(name); it != in_base_.end()) return it->second;
  if (const JointPosition* point = joints(name)) {
    if (!joints_to_pose_) {
      error = "position '" + name + "' is given in joint angles, and this arm has no joints to turn them into a "
              "pose (a Cartesian arm)";
      return std::nullopt;
    }
    auto out = joints_to_pose_(point->angles_deg, error);
    if (!out) error = "position '" + name + "' (joint angles): " + error;
    return out;
  }
  const auto it = taught_.find(name);
  if (it == taught_.end()) {
    error = "no position '" + name + "'" + base::did_you_mean(name, names());
    return std::nullopt;
  }
  if (it->second.frame.empty()) return it->second.relative;
  const auto frame = resolve_depth(it->second.frame, depth + 1, error);
  if (!frame) return std::nullopt;
  return *frame * it->second.relative;
}

std::optional<Eigen::Isometry3d> PositionTable::resolve(const Term& term, std::string& error) const {
  if (!term.literal.empty()) {
    const auto& v = term.literal;
    return pose(v[0], v[1], v[2], v[3], v[4], v[5]);
  }
  auto t = resolve(term.name, error);
  if (t && term.inverse) return t->inverse();
  return t;
}

std::optional<Eigen::Isometry3d> PositionTable::evaluate(const FrameExpr& expr, std::string& error) const {
  if (expr.kind == FrameExpr::Kind::PRODUCT) {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    for (const auto& term : expr.terms) {
      const auto t = resolve(term, error);
      if (!t) return std::nullopt;
      out = out * *t;
    }
    return out;
  }
  std::vector<Eigen::Vector3d> points;
  for (const auto& term : expr.terms) {
    const auto t = resolve(term, error);
    if (!t) return std::nullopt;
    points.push_back(t->translation());
  }
  // Origin at the first point, x towards the second, the xy plane through the third (VAL II's FRAME).
  const Eigen::Vector3d x = points[1] - points[0];
  const Eigen::Vector3d in_plane = points[2] - points[0];
  const Eigen::Vector3d z = x.cross(in_plane);
  if (x.norm() < 1e-6 || z.norm() < 1e-6 * x.norm() * in_plane.norm() || in_plane.norm() < 1e-6) {
    error = "FRAME(" + expr.terms[0].name + ", " + expr.terms[1].name + ", " + expr.terms[2].name +
            "): the three points lie on one line";
    return std::nullopt;
  }
  Eigen::Matrix3d r;
  r.col(0) = x.normalized();
  r.col(2) = z.normalized();
  r.col(1) = r.col(2).cross(r.col(0));
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = r;
  out.translation() = points[0];
  return out;
}

namespace {
// The line a position of the file was first taught on, or 0.
int first_line(const PositionTable& table, const std::string& name) {
  if (const auto it = table.taught().find(name); it != table.taught().end()) return it->second.line;
  if (const JointPosition* point = table.joints(name)) return point->line;
  return 0;
}

// `name joints j1 j2 j3 j4 j5 j6`: a precision point; nullopt after reporting what is wrong.
template <typename Problem>
std::optional<JointPosition> parse_joint_line(const std::vector<detail::Word>& words, Problem& problem) {
  constexpr std::size_t angles = 6;
  if (words.size() != 2 + angles) {
    const auto& last = words.back();
    problem(words.size() < 2 + angles ? last.column + static_cast<int>(last.text.size()) : words[2 + angles].column,
            "position '" + words[0].text + "' in joints needs six joint angles j1 ... j6 (degrees), got " +
                std::to_string(words.size() - 2));
    return std::nullopt;
  }
  JointPosition point;
  point.name = words[0].text;
  point.column = words[0].column;
  for (std::size_t i = 2; i < words.size(); ++i) {
    const auto n = detail::parse_number(words[i].text);
    if (!n) {
      problem(words[i].column, "expected a joint angle in degrees, got '" + words[i].text + "'");
      return std::nullopt;
    }
    point.angles_deg.push_back(*n);
  }
  return point;
}
}  // namespace

PositionParse parse_positions(const std::string& text, const std::string& file) {
  PositionParse result;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  std::vector<std::pair<std::string, detail::Word>> frames_named;  // checked once the whole file is read
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const auto words = detail::split_words(detail::strip_comment(raw));
    if (words.empty()) continue;
    auto problem = [&](int column, const std::string& message) {
      result.problems.push_back({{file, line, column}, message});
    };
    if (!detail::is_name(words[0].text)) {
      problem(words[0].column, "expected a position name, got '" + words[0].text + "'");
      continue;
    }
    if (words.size() >= 2 && detail::upper(words[1].text) == "JOINTS") {
      if (auto point = parse_joint_line(words, problem)) {
        if (const int first = first_line(result.table, point->name); first > 0) {
          problem(words[0].column, "position '" + point->name + "' is taught twice (first on line " +
                                       std::to_string(first) + ")");
        } else {
          point->line = line;
          result.table.teach_joints(std::move(*point));
        }
      }
      continue;
    }
    if (words.size() < 7) {
      problem(words.back().column + static_cast<int>(words.back().text.size()),
              "position '" + words[0].text + "' needs x y z roll pitch yaw (mm, degrees), got " +
                  std::to_string(words.size() - 1) + " number" + (words.size() == 2 ? "" : "s"));
      continue;
    }
    double v[6];
    bool good = true;
    for (std::size_t i = 0; i < 6 && good; ++i) {
      const auto n = detail::parse_number(words[i + 1].text);
      if (!n) {
        problem(words[i + 1].column, "expected a number, got '" + words[i + 1].text + "'");
        good = false;
      } else {
        v[i] = *n;
      }
    }
    if (!good) continue;
    TaughtPosition taught;
    taught.name = words[0].text;
    taught.line = line;
    taught.column = words[0].column;
    taught.relative = pose(v[0], v[1], v[2], v[3], v[4], v[5]);
    if (words.size() > 7) {
      if (words.size() != 9 || detail::upper(words[7].text) != "IN" || !detail::is_name(words[8].text)) {
        problem(words[7].column, "after the six numbers only 'in FRAME' may follow");
        continue;
      }
      taught.frame = words[8].text;
      frames_named.push_back({taught.name, words[8]});
    }
    if (const int first = first_line(result.table, taught.name); first > 0) {
      problem(words[0].column, "position '" + taught.name + "' is taught twice (first on line " +
                                   std::to_string(first) + ")");
      continue;
    }
    result.table.teach(taught);
  }
  for (const auto& [name, frame] : frames_named) {
    const int at = result.table.taught().at(name).line;
    std::string error;
    if (!result.table.has(frame.text)) {
      result.problems.push_back({{file, at, frame.column},
                                 "no frame '" + frame.text + "' in this file" +
                                     base::did_you_mean(frame.text, result.table.names())});
    } else if (result.table.joints(frame.text) != nullptr) {
      result.problems.push_back({{file, at, frame.column},
                                 "frame '" + frame.text + "' is given in joint angles: positions can be relative "
                                 "only to positions in x y z roll pitch yaw"});
    } else if (!result.table.resolve(name, error)) {
      result.problems.push_back({{file, at, frame.column}, error});
    }
  }
  return result;
}

PositionParse load_positions(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    PositionParse result;
    result.problems.push_back({{path, 0, 0}, "cannot read the position data"});
    return result;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_positions(buffer.str(), path);
}

std::vector<Problem> check_positions(const Program& program, const PositionTable& positions,
                                     const std::vector<std::string>& online) {
  std::vector<Problem> problems;
  std::set<std::string> known(online.begin(), online.end());
  for (const auto& n : positions.names()) known.insert(n);
  for (const auto& s : program.statements) {
    for (const Term* term : referenced_positions(s)) {
      if (known.count(term->name)) continue;
      problems.push_back({{program.file, s.line, term->column},
                          "no position '" + term->name + "' in the position data" +
                              base::did_you_mean(term->name, {known.begin(), known.end()})});
    }
    if (s.op == Op::FRAME) known.insert(s.frame_name);
  }
  return problems;
}

}  // namespace cellnet::robot
