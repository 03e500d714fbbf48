// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared by the YAML readers (nets, cell configurations): positions and key checks with file:line:col.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <initializer_list>
#include <string>
#include <vector>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/base/suggest.hpp"

namespace cellnet::base {

/// The 1-based position of a node (0:0 when yaml-cpp has none, e.g. for a missing node).
inline SourceLocation yaml_location(const std::string& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.is_null()) return SourceLocation{file, 0, 0};
  return SourceLocation{file, m.line + 1, m.column + 1};
}

/// Reports every key of `map` that is not in `allowed`, with a did-you-mean hint or the list of keys.
inline void check_keys(const std::string& file, const YAML::Node& map, const std::string& what,
                       std::initializer_list<const char*> allowed, Diagnostics& diag) {
  const std::vector<std::string> names(allowed.begin(), allowed.end());
  for (const auto& kv : map) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string{};
    if (std::find(names.begin(), names.end(), key) != names.end()) continue;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    const std::string hint = did_you_mean(key, names);
    diag.error(yaml_location(file, kv.first),
               "unknown key '" + key + "' in " + what + (hint.empty() ? " (expected one of: " + list + ")" : hint));
  }
}

/// Position of a YAML exception, for "YAML: ..." messages.
inline SourceLocation exception_location(const std::string& file, const YAML::Exception& e) {
  if (e.mark.is_null()) return SourceLocation{file, 0, 0};
  return SourceLocation{file, e.mark.line + 1, e.mark.column + 1};
}

}  // namespace cellnet::base
