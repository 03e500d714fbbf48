// SPDX-License-Identifier: Apache-2.0
#include "cellnet/base/compiler_style.hpp"

namespace cellnet::base {

const char* to_string(Severity severity) { return severity == Severity::WARNING ? "warning" : "error"; }

std::string format_compiler_style(const Diagnostic& diagnostic, Severity severity) {
  // format()'s own text with the severity put in after the place, so the two never drift apart.
  const Diagnostic placed{diagnostic.where, std::string(to_string(severity)) + ": " + diagnostic.message};
  return format(placed);
}

std::string format_compiler_style(const Diagnostics& diagnostics, Severity severity) {
  std::string out;
  for (const auto& item : diagnostics.items()) {
    out += format_compiler_style(item, severity);
    out += '\n';
  }
  return out;
}

}  // namespace cellnet::base
