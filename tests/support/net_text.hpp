// SPDX-License-Identifier: Apache-2.0
#pragma once
// Building nets from YAML text inside a test.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/net/io/yaml_reader.hpp"
#include "cellnet/net/validate.hpp"

namespace cellnet::test {

/// Parses and validates a net written inline; fails the test (and returns an empty net) on any problem.
inline net::Net net_from_text(const std::string& yaml) {
  auto result = net::parse_net_yaml(yaml, "inline.yaml");
  if (result.net) result.diagnostics.append(net::validate(*result.net));
  EXPECT_TRUE(result.ok()) << result.diagnostics.to_string();
  return result.net.value_or(net::Net{});
}

/// net_from_text, compiled.
inline std::shared_ptr<const net::CompiledNet> compile_text(const std::string& yaml) {
  return net::compile(net_from_text(yaml));
}

/// The diagnostics of a net written inline (parse and validate), as text.
inline std::string problems_of(const std::string& yaml) {
  auto result = net::parse_net_yaml(yaml, "inline.yaml");
  if (result.net) result.diagnostics.append(net::validate(*result.net));
  return result.diagnostics.to_string();
}

}  // namespace cellnet::test
