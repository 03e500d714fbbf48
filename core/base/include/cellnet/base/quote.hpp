// SPDX-License-Identifier: Apache-2.0
#pragma once
// Double-quoted strings with backslash escapes: the same form for Graphviz and for YAML scalars.

#include <string>

namespace cellnet::base {

/// `s` in double quotes, with '"' and '\\' escaped and a newline written as \\n.
inline std::string double_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace cellnet::base
