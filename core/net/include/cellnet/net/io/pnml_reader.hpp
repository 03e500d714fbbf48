// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Reading PNML (ISO/IEC 15909-2) place/transition nets; cellnet's own data in `<toolspecific tool="cellnet">`.

#include <string>
#include <string_view>

#include "cellnet/net/load_result.hpp"

namespace cellnet::net {

/// Parses a PNML document (P/T nets, nested pages); `file` names it in messages. Never throws.
/// Side loops with equal weights become read arcs. The net is `semantics: pt` unless its toolspecific says ce.
LoadResult parse_pnml(std::string_view text, const std::string& file);

/// Reads and parses one `.pnml` file; no validation, no expansion.
LoadResult read_pnml_file(const std::string& path);

}  // namespace cellnet::net
