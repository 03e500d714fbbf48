// SPDX-License-Identifier: Apache-2.0
#include "io_sequence.hpp"

#include <cctype>

namespace cellnet::machine {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (const unsigned char c : name) {
    if (!std::isalnum(c) && c != '_') return false;
  }
  return true;
}

}  // namespace

std::optional<std::vector<IoStep>> parse_io_sequence(const std::string& text, std::string& error) {
  std::vector<IoStep> steps;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const auto end = text.find_first_of(";,", begin);
    std::string item = trim(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    begin = end == std::string::npos ? text.size() + 1 : end + 1;
    if (item.empty()) continue;
    IoStep step;
    if (item.rfind("wait ", 0) == 0) {
      step.kind = IoStep::Kind::WAIT;
      item = trim(item.substr(5));
    } else if (item.rfind("set ", 0) == 0) {
      item = trim(item.substr(4));
    } else if (item.find('=') == std::string::npos) {
      error = "'" + item + "': expected OUTPUT=0|1, set OUTPUT=0|1 or wait INPUT[=0|1]";
      return std::nullopt;
    }
    const auto eq = item.find('=');
    step.signal = trim(item.substr(0, eq));
    if (eq != std::string::npos) {
      const std::string value = trim(item.substr(eq + 1));
      if (value != "0" && value != "1") {
        error = "'" + item + "': the value must be 0 or 1";
        return std::nullopt;
      }
      step.value = value == "1";
    }
    if (!valid_name(step.signal)) {
      error = "'" + item + "': '" + step.signal + "' is no I/O name (letters, digits, _)";
      return std::nullopt;
    }
    steps.push_back(step);
  }
  if (steps.empty()) {
    error = "an empty I/O sequence";
    return std::nullopt;
  }
  return steps;
}

}  // namespace cellnet::machine
