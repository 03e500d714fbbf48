// SPDX-License-Identifier: Apache-2.0
// Macro places are replaced by their subnets at load time, with qualified names (paper Fig. 2, 4c, 17).
#include <gtest/gtest.h>

#include "cellnet/engine/engine.hpp"
#include "cellnet/net/load.hpp"
#include "test_paths.hpp"

namespace cellnet::engine {
namespace {

using test::scratch_dir;
using test::write_file;

const char* const LOADING = R"(
interface: {entry: [grasp], exit: [returned]}
places:
  - {id: grasp, action: {device: hand, command: GRASP}}
  - placed
  - returned
transitions:
  - {id: put, in: [grasp], out: [placed], permissive: ["done:grasp"]}
  - {id: back, in: [placed], out: [returned], inhibitive: ["place:grasp"]}
)";

const char* const TOP = R"(
places:
  - {id: idle, tokens: 1}
  - {id: loading, subnet: sub/loading.yaml, controller: arm}
  - finished
transitions:
  - {id: begin, in: [idle], out: [loading]}
  - {id: end, in: [loading], out: [finished]}
)";

TEST(MacroExpansion, MacroPlaceIsReplacedByItsSubnetWithQualifiedNames) {
  const auto dir = scratch_dir();
  write_file(dir, "sub/loading.yaml", LOADING);
  auto sut = net::load_net(write_file(dir, "top.yaml", TOP));
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  const net::Net& net = *sut.net;
  EXPECT_EQ(net.find_place("loading"), nullptr);
  ASSERT_NE(net.find_place("loading/grasp"), nullptr);
  EXPECT_EQ(net.find_place("loading/grasp")->controller, "arm");
  EXPECT_EQ(net.find_transition("begin")->outputs[0].place, "loading/grasp");
  EXPECT_EQ(net.find_transition("end")->inputs[0].place, "loading/returned");
  EXPECT_EQ(net.find_transition("loading/put")->permissive[0].text, "done:loading/grasp");
  EXPECT_EQ(net.find_transition("loading/back")->inhibitive[0].text, "place:loading/grasp");
}

TEST(MacroExpansion, ExpandedNetRunsTheSubnetBetweenTheMacrosTransitions) {
  const auto dir = scratch_dir();
  write_file(dir, "sub/loading.yaml", LOADING);
  auto loaded = net::load_net(write_file(dir, "top.yaml", TOP));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  Engine sut(compile(*loaded.net));
  sut.run();
  const auto grasp = static_cast<net::PlaceId>(sut.net().find_place("loading/grasp"));
  EXPECT_EQ(sut.marking()[grasp], 1U);
  sut.report_status(grasp, CommandStatus::DONE);
  sut.run();
  EXPECT_EQ(sut.marking()[static_cast<net::PlaceId>(sut.net().find_place("finished"))], 1U);
  std::uint32_t total = 0;
  for (auto m : sut.marking()) total += m;
  EXPECT_EQ(total, 1U) << "expansion must keep the net safe: one token in, one token out";
}

TEST(MacroExpansion, MarkedMacroPlaceMarksTheEntryPlaces) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", "interface: {entry: [a], exit: [b]}\nplaces: [a, b]\ntransitions: [{id: t, in: [a], out: [b]}]\n");
  auto loaded = net::load_net(write_file(dir, "top.yaml", "places: [{id: m, subnet: s.yaml, tokens: 1}]\ntransitions: []\n"));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  EXPECT_EQ(loaded.net->find_place("m/a")->tokens, 1U);
}

TEST(MacroExpansion, NestedSubnetsGetNestedNames) {
  const auto dir = scratch_dir();
  write_file(dir, "inner.yaml", "interface: {entry: [x], exit: [y]}\nplaces: [x, y]\ntransitions: [{id: t, in: [x], out: [y]}]\n");
  write_file(dir, "outer.yaml",
             "interface: {entry: [a], exit: [b]}\nplaces: [a, {id: mid, subnet: inner.yaml}, b]\n"
             "transitions: [{id: u, in: [a], out: [mid]}, {id: v, in: [mid], out: [b]}]\n");
  auto loaded = net::load_net(write_file(dir, "top.yaml", "places: [{id: m, subnet: outer.yaml}]\ntransitions: []\n"));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  EXPECT_NE(loaded.net->find_place("m/mid/x"), nullptr);
  EXPECT_EQ(loaded.net->find_transition("m/u")->outputs[0].place, "m/mid/x");
}

TEST(MacroExpansion, MissingSubnetFileIsRefusedAtTheMacroPlace) {
  const auto dir = scratch_dir();
  const auto top = write_file(dir, "top.yaml", "places:\n  - {id: m, subnet: gone.yaml}\ntransitions: []\n");
  auto sut = net::load_net(top);
  EXPECT_FALSE(sut.ok());
  EXPECT_EQ(sut.diagnostics.to_string(),
            top + ":2:5: subnet file '" + (dir / "gone.yaml").string() + "' of macro place 'm' does not exist\n");
}

TEST(MacroExpansion, CircularIncludeIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir, "a.yaml", "interface: {entry: [p], exit: [p]}\nplaces: [{id: p, subnet: b.yaml}]\ntransitions: []\n");
  write_file(dir, "b.yaml", "interface: {entry: [q], exit: [q]}\nplaces: [{id: q, subnet: a.yaml}]\ntransitions: []\n");
  auto sut = net::load_net((dir / "a.yaml").string());
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("circular subnet include"), std::string::npos)
      << sut.diagnostics.to_string();
}

TEST(MacroExpansion, SubnetWithoutInterfaceIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", "places: [a]\ntransitions: []\n");
  auto sut = net::load_net(write_file(dir, "top.yaml", "places: [{id: m, subnet: s.yaml}]\ntransitions: []\n"));
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("has no `interface:`"), std::string::npos);
}

TEST(MacroExpansion, ErrorsInsideASubnetNameTheSubnetFile) {
  const auto dir = scratch_dir();
  const auto sub = write_file(dir, "s.yaml", "interface: {entry: [a], exit: [a]}\nplaces: [a]\ntransitions: [{id: t, in: [zz]}]\n");
  auto sut = net::load_net(write_file(dir, "top.yaml", "places: [{id: m, subnet: s.yaml}]\ntransitions: []\n"));
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find(sub + ":3:28: transition 't' input 'zz'"), std::string::npos)
      << sut.diagnostics.to_string();
}

TEST(MacroExpansion, PlaceGateOnAMacroPlaceIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", "interface: {entry: [a], exit: [a]}\nplaces: [a]\ntransitions: []\n");
  auto sut = net::load_net(write_file(dir, "top.yaml",
                                 "places: [{id: m, subnet: s.yaml}, x]\n"
                                 "transitions: [{id: t, in: [x], permissive: [\"place:m\"]}]\n"));
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("names macro place 'm'"), std::string::npos);
}

}  // namespace
}  // namespace cellnet::engine
