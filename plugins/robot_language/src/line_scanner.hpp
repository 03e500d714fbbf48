// SPDX-License-Identifier: Apache-2.0
#pragma once
// Splits one line of a program or position file into words with their columns, and reads numbers.

#include <cctype>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace cellnet::robot::detail {

/// A word of a line and its 1-based column.
struct Word {
  std::string text;
  int column = 0;
};

/// The line without its `#` comment.
inline std::string strip_comment(const std::string& line) {
  const auto hash = line.find('#');
  return hash == std::string::npos ? line : line.substr(0, hash);
}

/// Whitespace-separated words of `line` (comment already stripped).
inline std::vector<Word> split_words(const std::string& line) {
  std::vector<Word> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    words.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return words;
}

/// A finite decimal number, the whole of `text`; nullopt otherwise.
inline std::optional<double> parse_number(const std::string& text) {
  if (text.empty() || text.size() > 64) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !(v == v) || v > 1e9 || v < -1e9) return std::nullopt;
  return v;
}

/// A name: a letter or `_`, then letters, digits, `_` or `.`.
inline bool is_name(const std::string& text) {
  if (text.empty() || text.size() > 64) return false;
  if (!std::isalpha(static_cast<unsigned char>(text[0])) && text[0] != '_') return false;
  for (char c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.') return false;
  }
  return true;
}

/// Upper-case copy (keywords are not case-sensitive; names are).
inline std::string upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace cellnet::robot::detail
