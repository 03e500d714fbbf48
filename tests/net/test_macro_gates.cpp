// SPDX-License-Identifier: Apache-2.0
// Gates that name a place inside a macro place's subnet (`place:M/P`, `timeout:M/P`): accepted before
// expansion, checked against the expanded net.
#include <gtest/gtest.h>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "test_paths.hpp"

namespace cellnet::net {
namespace {

const char* const SUBNET = R"(
interface: {entry: [a], exit: [b]}
places: [a, {id: b, action: {device: arm, command: MOVE, timeout: 2}}]
transitions: [{id: t, in: [a], out: [b]}]
)";

TEST(MacroGates, GateOnAPlaceOfASubnetIsAcceptedAndResolvedAfterExpansion) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "sub.yaml", SUBNET);
  const auto top = test::write_file(dir, "top.yaml", R"(
places: [{id: s, tokens: 1}, {id: m, subnet: sub.yaml}, e, {id: w, tokens: 1}, x]
transitions:
  - {id: go, in: [s], out: [m]}
  - {id: leave, in: [m], out: [e]}
  - {id: watch, in: [w], out: [x], permissive: ["place:m/a"], inhibitive: ["timeout:m/b"]}
)");
  LoadResult sut = load_net(top);
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  auto net = compile(*sut.net);
  const auto watch = static_cast<TransitionId>(net->find_transition("watch"));
  ASSERT_EQ(net->permissive[watch].size(), 1U);
  EXPECT_EQ(net->permissive[watch][0].kind, GateKind::PLACE);
  EXPECT_EQ(net->permissive[watch][0].index, static_cast<PlaceId>(net->find_place("m/a")));
  EXPECT_GE(net->find_signal("timeout:m/b"), 0);
}

TEST(MacroGates, GateOnAMissingPlaceOfASubnetIsRefusedAfterExpansion) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "sub.yaml", SUBNET);
  const auto top = test::write_file(dir, "top.yaml", R"(
places: [{id: s, tokens: 1}, {id: m, subnet: sub.yaml}, e]
transitions:
  - {id: go, in: [s], out: [m]}
  - {id: leave, in: [m], out: [e], permissive: ["place:m/nowhere"]}
)");
  LoadResult sut = load_net(top);
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("'m/nowhere' is not a place of this net"), std::string::npos)
      << sut.diagnostics.to_string();
}

TEST(MacroGates, QualifiedGateOnAPlainPlaceIsStillRefusedBeforeExpansion) {
  const auto dir = test::scratch_dir();
  const auto top = test::write_file(dir, "top.yaml", R"(
places: [{id: s, tokens: 1}, e]
transitions: [{id: go, in: [s], out: [e], permissive: ["place:s/a"]}]
)");
  LoadResult sut = load_net(top);
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("'s/a' is not a place of this net"), std::string::npos)
      << sut.diagnostics.to_string();
}

}  // namespace
}  // namespace cellnet::net
