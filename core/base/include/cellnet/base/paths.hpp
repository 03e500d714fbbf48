// SPDX-License-Identifier: Apache-2.0
#pragma once
// Path helpers shared by the readers: a path written in a file is relative to that file.

#include <filesystem>
#include <string>

namespace cellnet::base {

/// `relative` as seen from the directory of `file`; absolute paths are kept.
inline std::string resolve_relative(const std::string& file, const std::string& relative) {
  std::filesystem::path p(relative);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

}  // namespace cellnet::base
