#pragma once
/// @file Reading net files: parse, validate, expand macro places. Every problem comes back with file:line:col.

#include <optional>
#include <string>
#include <string_view>

#include "cellnet/core/diagnostic.hpp"
#include "cellnet/core/net.hpp"

namespace cellnet::core {

/// A net, when one could be made, and everything wrong with the input.
struct LoadResult {
  std::optional<Net> net;
  Diagnostics diagnostics;
  /// True when a net was made and no problem was found.
  [[nodiscard]] bool ok() const { return net.has_value() && diagnostics.ok(); }
};

/// Parses one YAML net text without expanding macros or validating references; `file` names it in messages.
LoadResult parse_net_yaml(std::string_view text, const std::string& file);

/// Reads and parses one net file (YAML, or PNML by its `.pnml` ending); no expansion, no validation.
LoadResult read_net_file(const std::string& path);

/// Checks one net on its own (references, ids, weights, capacities, gates) without opening subnets.
Diagnostics validate(const Net& net);

/// Reads, validates and expands a net file: the flat net the engine runs and `export` shows.
/// Subnet files are resolved against the file that names them; a missing or circular include is an error.
LoadResult load_net(const std::string& path);

/// load_net of a net whose text is given (a hot reload sends it): `path` names it in messages and is what its
/// subnets and files resolve against.
LoadResult load_net_text(std::string_view text, const std::string& path);

}  // namespace cellnet::core
