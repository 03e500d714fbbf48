// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Reading the YAML net format: one text to a net, without expansion or validation.

#include <string>
#include <string_view>

#include "cellnet/net/load_result.hpp"

namespace cellnet::net {

/// Parses one YAML net text without expanding macros or validating references; `file` names it in messages.
LoadResult parse_net_yaml(std::string_view text, const std::string& file);

}  // namespace cellnet::net
