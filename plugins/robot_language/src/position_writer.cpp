// SPDX-License-Identifier: Apache-2.0
#include "cellnet/robot_language/position_writer.hpp"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unistd.h>

#include "cellnet/base/text_file.hpp"
#include "cellnet/robot_language/position_data.hpp"
#include "line_scanner.hpp"

namespace cellnet::robot {

namespace {

/// The name padded to the shipped files' first column.
std::string name_column(const std::string& name) {
  std::string line = name;
  if (line.size() < 12) line.resize(12, ' ');
  return line;
}

/// `name x y z roll pitch yaw [in FRAME]`, in the shipped files' columns.
std::string position_line(const std::string& name, const Eigen::Isometry3d& relative, const std::string& frame) {
  const auto v = pose_numbers(relative);
  char numbers[128];
  std::snprintf(numbers, sizeof numbers, " %8.2f %8.2f %8.2f %6.2f %6.2f %7.2f", v[0], v[1], v[2], v[3], v[4], v[5]);
  std::string line = name_column(name) + numbers;
  if (!frame.empty()) line += "  in " + frame;
  return line;
}

/// `name joints j1 ... j6`: thousandths of a degree, a hundredth of a millimetre at a metre's reach.
std::string joints_line(const std::string& name, const std::vector<double>& angles_deg) {
  assert(angles_deg.size() == 6 && "a precision point has six joint angles");
  std::string line = name_column(name) + " joints";
  for (const double angle : angles_deg) {
    char number[32];
    std::snprintf(number, sizeof number, " %9.3f", angle);
    line += number;
  }
  return line;
}

/// `text` with the line of position `name` replaced by `taught` (its comment kept), or `taught` appended.
std::string with_line(const std::string& text, const std::string& name, const std::string& taught) {
  std::istringstream in(text);
  std::string out;
  std::string raw;
  bool replaced = false;
  while (std::getline(in, raw)) {
    const bool crlf = !raw.empty() && raw.back() == '\r';
    if (crlf) raw.pop_back();
    const std::string code = detail::strip_comment(raw);
    const auto words = detail::split_words(code);
    if (!replaced && !words.empty() && words[0].text == name) {
      // The comment stays in its column, or one space after the new numbers when they are longer.
      const std::string comment = raw.substr(code.size());
      std::string line = taught;
      if (!comment.empty()) line.resize(std::max(line.size() + 1, code.size()), ' ');
      raw = line + comment;
      replaced = true;
    }
    out += raw + (crlf ? "\r\n" : "\n");
  }
  if (!replaced) out += taught + "\n";
  return out;
}

/// The file at `path` (created when missing) with the line of `name` made `taught`, replaced at once.
std::string record_line(const std::string& path, const std::string& name, const std::string& taught) {
  std::string text;
  if (std::filesystem::exists(path)) {
    std::optional<std::string> read = base::read_text_file(path);
    if (!read) return "cannot read " + path;
    text = std::move(*read);
  }
  const std::string updated = with_line(text, name, taught);
  // A teaching session interrupted half-way must not leave half a file behind.
  const std::string temporary = path + ".teach-" + std::to_string(getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!(out << updated) || !out.flush()) return "cannot write " + temporary;
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    return "cannot replace " + path + ": " + ec.message();
  }
  return {};
}

}  // namespace

std::string with_position(const std::string& text, const std::string& name, const Eigen::Isometry3d& relative,
                          const std::string& frame) {
  return with_line(text, name, position_line(name, relative, frame));
}

std::string with_joints(const std::string& text, const std::string& name, const std::vector<double>& angles_deg) {
  return with_line(text, name, joints_line(name, angles_deg));
}

std::string record_position(const std::string& path, const std::string& name, const Eigen::Isometry3d& relative,
                            const std::string& frame) {
  return record_line(path, name, position_line(name, relative, frame));
}

std::string record_joints(const std::string& path, const std::string& name, const std::vector<double>& angles_deg) {
  return record_line(path, name, joints_line(name, angles_deg));
}

}  // namespace cellnet::robot
