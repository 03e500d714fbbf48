// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Writing a net in the YAML net format (read back by io/yaml_reader.hpp to the same net).

#include <string>

#include "cellnet/net/net.hpp"

namespace cellnet::net {

/// The net in the YAML net format. File paths inside are written relative to `output_file`'s directory
/// (empty: relative to the current directory), so the written file reads back to the same net.
std::string to_yaml(const Net& net, const std::string& output_file = {});

}  // namespace cellnet::net
