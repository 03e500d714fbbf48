// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The line reader of the mobile robot's small text formats (map, route program, position data), and
/// the reader of their one-line lists (`X0,Y0,X1,Y1;...`).

#include <algorithm>
#include <istream>
#include <sstream>
#include <string>

namespace cellnet::mobile {

/// Calls `each(first_word, rest_of_line)` for every line that is not blank once `#` comments are cut; `each`
/// returns "" or what is wrong, which stops the reading with `error` = "FILE:LINE: what". Returns true when
/// every line was accepted.
template <typename Each>
bool for_each_line(std::istream& in, const std::string& file, std::string& error, Each each) {
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first)) continue;
    if (std::string why = each(first, fields); !why.empty()) {
      error = file + ":" + std::to_string(number) + ": " + why;
      return false;
    }
  }
  return true;
}

/// Calls `each(fields)` for every item of a `;`-separated list that is not blank, its commas read as spaces;
/// `each` returns false to stop. Returns true when every item was accepted.
template <typename Each>
bool for_each_item(const std::string& text, Each each) {
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    std::replace(item.begin(), item.end(), ',', ' ');
    std::istringstream fields(item);
    if (!each(fields)) return false;
  }
  return true;
}

}  // namespace cellnet::mobile
