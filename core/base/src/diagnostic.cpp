// SPDX-License-Identifier: Apache-2.0
#include "cellnet/base/diagnostic.hpp"

namespace cellnet::base {

std::string format(const Diagnostic& diagnostic) {
  std::string out = diagnostic.where.file;
  if (diagnostic.where.line > 0) {
    out += ':' + std::to_string(diagnostic.where.line);
    if (diagnostic.where.column > 0) out += ':' + std::to_string(diagnostic.where.column);
  }
  out += ": ";
  out += diagnostic.message;
  return out;
}

void Diagnostics::error(SourceLocation where, std::string message) {
  items_.push_back(Diagnostic{std::move(where), std::move(message)});
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

std::string Diagnostics::to_string() const {
  std::string out;
  for (const auto& item : items_) {
    out += format(item);
    out += '\n';
  }
  return out;
}

}  // namespace cellnet::base
