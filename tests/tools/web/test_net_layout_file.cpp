// SPDX-License-Identifier: Apache-2.0
// The live page's "save layout": a net file's `layout:` section replaced or appended, the rest of the file kept
// byte for byte, and what is written read back by the net loader.
#include <gtest/gtest.h>

#include "cellnet/base/text_file.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "net_layout_file.hpp"
#include "test_paths.hpp"

namespace cellnet::cli {
namespace {

const char* const NET = R"(# a comment that stays
net: small
places: [{id: s, tokens: 1}, e]   # so does this one
transitions: [{id: go, in: [s], out: [e]}]
)";

TEST(NetLayoutFile, ANetWithoutALayoutGetsOneAppended) {
  const std::string out = with_layout(NET, {{"s", {10, 20.25}}, {"go", {-3.04, 0}}});
  EXPECT_EQ(out.substr(0, std::string(NET).size()), NET);
  EXPECT_NE(out.find("layout:"), std::string::npos);
  EXPECT_NE(out.find("\n  \"go\": [-3, 0]\n  \"s\": [10, 20.2]\n"), std::string::npos) << out;
}

TEST(NetLayoutFile, AnExistingLayoutIsReplacedWhereItStandsAndTheRestKept) {
  const std::string before = std::string(NET) + "layout:\n  s: [1, 2]\n  e: [3, 4]\n\nderived: {x: \"place:s\"}\n";
  const std::string out = with_layout(before, {{"e", {5, 6}}});
  EXPECT_EQ(out.find("[1, 2]"), std::string::npos) << out;
  EXPECT_NE(out.find("  \"e\": [5, 6]\nderived: {x: \"place:s\"}\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("layout:"), out.rfind("layout:")) << "one layout section: " << out;
  EXPECT_EQ(out.substr(0, std::string(NET).size()), NET);
}

TEST(NetLayoutFile, AFlowStyleLayoutIsReplacedToo) {
  const std::string out = with_layout(std::string(NET) + "layout: {s: [1, 2]}\n", {{"s", {7, 8}}});
  EXPECT_EQ(out.find("{s: [1, 2]}"), std::string::npos) << out;
  EXPECT_NE(out.find("\"s\": [7, 8]"), std::string::npos) << out;
}

TEST(NetLayoutFile, WhatIsSavedLoadsBackAsThePositionsOfThePlacesAndTransitions) {
  const auto dir = test::scratch_dir();
  const auto file = test::write_file(dir, "small.yaml", NET);
  ASSERT_EQ(save_layout(file, {{"s", {10, 20}}, {"e", {110, 20}}, {"go", {60, 20}}}), "");
  ASSERT_EQ(save_layout(file, {{"s", {15, 25}}, {"e", {110, 20}}, {"go", {60, 20}}}), "") << "saved twice";
  EXPECT_NE(base::read_text_file(file)->find("# so does this one"), std::string::npos);
  auto loaded = net::load_net(file);
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  auto compiled = net::compile(*loaded.net);
  const auto& s = compiled->place_position[compiled->find_place("s")];
  ASSERT_TRUE(s);
  EXPECT_EQ(s->x, 15);
  EXPECT_EQ(s->y, 25);
  EXPECT_TRUE(compiled->transition_position[compiled->find_transition("go")]);
}

TEST(NetLayoutFile, AFileThatCannotBeReadSaysSo) {
  EXPECT_NE(save_layout("/nonexistent/net.yaml", {{"s", {1, 2}}}).find("cannot read the net file"), std::string::npos);
}

}  // namespace
}  // namespace cellnet::cli
