// SPDX-License-Identifier: Apache-2.0
// What a loaded net keeps for drawing it: the macro places it was expanded from (outer before inner), and the
// `layout:` section's positions on the expanded places and transitions (a subnet's qualified like its elements).
#include <gtest/gtest.h>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "test_paths.hpp"

namespace cellnet::net {
namespace {

void write_subnets(const std::string& dir) {
  test::write_file(dir, "inner.yaml", R"(
interface: {entry: [a], exit: [b]}
places: [a, b]
transitions: [{id: t, in: [a], out: [b]}]
layout: {a: [5, 6]}
)");
  test::write_file(dir, "outer.yaml", R"(
interface: {entry: [begin], exit: [end]}
places: [begin, {id: inner, subnet: inner.yaml}, end]
transitions: [{id: enter, in: [begin], out: [inner]}, {id: leave, in: [inner], out: [end]}]
)");
}

TEST(NetLayout, TheExpandedNetNamesItsMacrosOuterFirst) {
  const auto dir = test::scratch_dir();
  write_subnets(dir);
  const auto top = test::write_file(dir, "top.yaml", R"(
places: [{id: s, tokens: 1}, {id: m, subnet: outer.yaml}, e]
transitions: [{id: go, in: [s], out: [m]}, {id: done, in: [m], out: [e]}]
)");
  LoadResult sut = load_net(top);
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  auto net = compile(*sut.net);
  ASSERT_EQ(net->macros.size(), 2U);
  EXPECT_EQ(net->macros[0], "m");
  EXPECT_EQ(net->macros[1], "m/inner");
  EXPECT_GE(net->find_place("m/inner/a"), 0);
}

TEST(NetLayout, TheLayoutSectionPlacesElementsAsExpandedAndOverridesTheirOwnPosition) {
  const auto dir = test::scratch_dir();
  write_subnets(dir);
  const auto top = test::write_file(dir, "top.yaml", R"(
places: [{id: s, tokens: 1, position: [1, 1]}, {id: m, subnet: outer.yaml}, e]
transitions: [{id: go, in: [s], out: [m]}, {id: done, in: [m], out: [e]}]
layout:
  s: [10, 20]
  go: [30.5, -4]
  m/begin: [7, 8]
)");
  LoadResult sut = load_net(top);
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  auto net = compile(*sut.net);
  const auto at = [&](const std::string& place) { return net->place_position[net->find_place(place)]; };
  ASSERT_TRUE(at("s"));
  EXPECT_EQ(at("s")->x, 10);
  EXPECT_EQ(at("s")->y, 20);
  ASSERT_TRUE(at("m/begin"));
  EXPECT_EQ(at("m/begin")->x, 7);
  ASSERT_TRUE(at("m/inner/a")) << "the subnet's own layout, qualified";
  EXPECT_EQ(at("m/inner/a")->y, 6);
  EXPECT_FALSE(at("e"));
  const auto& go = net->transition_position[net->find_transition("go")];
  ASSERT_TRUE(go);
  EXPECT_EQ(go->x, 30.5);
  EXPECT_EQ(go->y, -4);
}

TEST(NetLayout, ALayoutNameThatIsNoElementIsAnErrorAtItsLine) {
  const auto dir = test::scratch_dir();
  const auto top = test::write_file(dir, "top.yaml", R"(places: [{id: s, tokens: 1}, e]
transitions: [{id: go, in: [s], out: [e]}]
layout:
  s: [1, 2]
  nowhere: [3, 4]
)");
  LoadResult sut = load_net(top);
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("top.yaml:5:3: `layout` names 'nowhere', which is no place or transition"),
            std::string::npos)
      << sut.diagnostics.to_string();
}

TEST(NetLayout, ALayoutEntryThatIsNoPairOfNumbersIsAnError) {
  const auto dir = test::scratch_dir();
  const auto top = test::write_file(dir, "top.yaml", R"(places: [{id: s, tokens: 1}, e]
transitions: [{id: go, in: [s], out: [e]}]
layout: {s: [1]}
)");
  LoadResult sut = load_net(top);
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("`position` must be a list of two numbers"), std::string::npos)
      << sut.diagnostics.to_string();
}

}  // namespace
}  // namespace cellnet::net
