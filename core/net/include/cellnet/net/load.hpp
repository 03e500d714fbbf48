// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Reading net files: parse, validate, expand macro places. Every problem comes back with file:line:col.

#include <string>
#include <string_view>

#include "cellnet/net/load_result.hpp"

namespace cellnet::net {

/// Reads and parses one net file (YAML, or PNML by its `.pnml` ending); no expansion, no validation.
LoadResult read_net_file(const std::string& path);

/// Reads, validates and expands a net file: the flat net the engine runs and `export` shows.
/// Subnet files are resolved against the file that names them; a missing or circular include is an error.
LoadResult load_net(const std::string& path);

/// load_net of a net whose text is given (a hot reload sends it): `path` names it in messages and is what its
/// subnets and files resolve against.
LoadResult load_net_text(std::string_view text, const std::string& path);

}  // namespace cellnet::net
