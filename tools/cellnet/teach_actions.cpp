// SPDX-License-Identifier: Apache-2.0
#include "teach_actions.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <sstream>
#include <utility>

namespace cellnet::cli {
namespace {

using Op = TeachAction::Op;

TeachAction jog(int axis, double sign, std::string text) {
  TeachAction a;
  a.op = Op::JOG;
  a.axis = axis;
  a.sign = sign;
  a.text = std::move(text);
  return a;
}

TeachAction joint_jog(int joint, double sign) {
  TeachAction a = jog(joint, sign, "j" + std::to_string(joint + 1) + (sign > 0 ? "+" : "-"));
  a.op = Op::JOINT_JOG;
  return a;
}

TeachAction simple(Op op, std::string text) {
  TeachAction a;
  a.op = op;
  a.text = std::move(text);
  return a;
}

TeachAction mode(bool joints, std::string text) {
  TeachAction a = simple(Op::MODE, std::move(text));
  a.joint_mode = joints;
  return a;
}

/// The jogs by their script words.
std::optional<TeachAction> jog_word(const std::string& word) {
  struct Named {
    const char* word;
    int axis;
    double sign;
  };
  static constexpr std::array<Named, 14> jogs = {{{"x+", 0, 1}, {"x-", 0, -1}, {"y+", 1, 1}, {"y-", 1, -1},
                                                 {"z+", 2, 1}, {"z-", 2, -1}, {"yaw+", 3, 1}, {"yaw-", 3, -1},
                                                 {"right", 0, 1}, {"left", 0, -1}, {"up", 1, 1}, {"down", 1, -1},
                                                 {"pageup", 2, 1}, {"pagedown", 2, -1}}};
  for (const auto& j : jogs) {
    if (word == j.word) return jog(j.axis, j.sign, word);
  }
  if (word.size() == 3 && word[0] == 'j' && word[1] >= '1' && word[1] < '1' + teach_joint_count &&
      (word[2] == '+' || word[2] == '-')) {
    return joint_jog(word[1] - '1', word[2] == '+' ? 1 : -1);
  }
  return std::nullopt;
}

bool is_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (const char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

}  // namespace

std::optional<TeachAction> parse_teach_line(const std::string& line, std::string& error) {
  error.clear();
  std::istringstream in(line.substr(0, line.find('#')));
  std::string word;
  if (!(in >> word)) return std::nullopt;
  std::string argument;
  const bool has_argument = static_cast<bool>(in >> argument);
  std::string rest;
  if (in >> rest) {
    error = "unexpected '" + rest + "' after '" + word + " " + argument + "'";
    return std::nullopt;
  }
  const auto no_argument = [&](TeachAction a) -> std::optional<TeachAction> {
    if (!has_argument) return a;
    error = "'" + word + "' takes no argument, got '" + argument + "'";
    return std::nullopt;
  };
  if (auto j = jog_word(word)) return no_argument(*j);
  if (word == "open") return no_argument(simple(Op::OPEN, word));
  if (word == "close") return no_argument(simple(Op::CLOSE, word));
  if (word == "where") return no_argument(simple(Op::WHERE, word));
  if (word == "joints" || word == "tool") return no_argument(mode(word == "joints", word));
  if (word == "q" || word == "quit") return no_argument(simple(Op::QUIT, word));
  if (word == "step") {
    char* end = nullptr;
    const double mm = has_argument ? std::strtod(argument.c_str(), &end) : 0;
    if (!has_argument || *end != '\0' || !(mm > 0) || mm > 1000) {
      error = "step needs a size in mm above 0 and at most 1000, got '" + argument + "'";
      return std::nullopt;
    }
    TeachAction a = simple(Op::STEP, word + " " + argument);
    a.value = mm;
    return a;
  }
  if (word == "r" || word == "record") {
    if (!is_name(argument)) {
      error = "'" + word + "' needs a position name (letters, digits, _), got '" + argument + "'";
      return std::nullopt;
    }
    TeachAction a = simple(Op::RECORD, word + " " + argument);
    a.name = argument;
    return a;
  }
  error = "unknown teach action '" + word +
          "' (x+ x- y+ y- z+ z- yaw+ yaw-, j1+ ... j6-, joints, tool, step MM, open, close, r NAME, where, q)";
  return std::nullopt;
}

std::optional<TeachAction> teach_key(const std::string& key, double step, TeachKeys& keys) {
  const auto keys_mode = [&] {
    return mode(keys.joints, keys.joints ? "joint mode: arrows jog joint " + std::to_string(keys.joint + 1) +
                                               " (1-6 choose the joint, j back to the tool; r records joint angles)"
                                         : "tool mode: arrows jog x/y, page keys z");
  };
  if (key == "j") {
    keys.joints = !keys.joints;
    return keys_mode();
  }
  if (keys.joints) {
    if (key.size() == 1 && key[0] >= '1' && key[0] < '1' + teach_joint_count) {
      keys.joint = key[0] - '1';
      return keys_mode();
    }
    if (key == "\x1b[C" || key == "\x1b[A") return joint_jog(keys.joint, 1);
    if (key == "\x1b[D" || key == "\x1b[B") return joint_jog(keys.joint, -1);
  }
  if (key == "\x1b[C") return jog(0, 1, "right (x+)");
  if (key == "\x1b[D") return jog(0, -1, "left (x-)");
  if (key == "\x1b[A") return jog(1, 1, "up (y+)");
  if (key == "\x1b[B") return jog(1, -1, "down (y-)");
  if (key == "\x1b[5~") return jog(2, 1, "page up (z+)");
  if (key == "\x1b[6~") return jog(2, -1, "page down (z-)");
  if (key == ">") return jog(3, 1, "> (yaw+)");
  if (key == "<") return jog(3, -1, "< (yaw-)");
  if (key == "+" || key == "-") {
    TeachAction a = simple(Op::STEP, key);
    a.value = std::clamp(key == "+" ? step * 2 : step / 2, 0.1, 1000.0);
    return a;
  }
  if (key == "o") return simple(Op::OPEN, "open");
  if (key == "c") return simple(Op::CLOSE, "close");
  if (key == "w") return simple(Op::WHERE, "where");
  if (key == "r") return simple(Op::RECORD, "record");
  if (key == "q" || key == "\x04") return simple(Op::QUIT, "quit");
  return std::nullopt;
}

}  // namespace cellnet::cli
