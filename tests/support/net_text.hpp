#pragma once
// Building nets from YAML text inside a test.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"

namespace cellnet::test {

/// Parses and validates a net written inline; fails the test (and returns an empty net) on any problem.
inline core::Net net_from_text(const std::string& yaml) {
  auto result = core::parse_net_yaml(yaml, "inline.yaml");
  if (result.net) result.diagnostics.append(core::validate(*result.net));
  EXPECT_TRUE(result.ok()) << result.diagnostics.to_string();
  return result.net.value_or(core::Net{});
}

/// net_from_text, compiled.
inline std::shared_ptr<const core::CompiledNet> compile_text(const std::string& yaml) {
  return core::compile(net_from_text(yaml));
}

/// The diagnostics of a net written inline (parse and validate), as text.
inline std::string problems_of(const std::string& yaml) {
  auto result = core::parse_net_yaml(yaml, "inline.yaml");
  if (result.net) result.diagnostics.append(core::validate(*result.net));
  return result.diagnostics.to_string();
}

}  // namespace cellnet::test
