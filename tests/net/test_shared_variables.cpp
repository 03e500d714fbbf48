// SPDX-License-Identifier: Apache-2.0
// The net format's shared variables (paper Fig. 18): reading, validation, qualification in subnets, the
// compiled holder handovers of P and V, and the `/NAME` lookup a device uses.
#include <gtest/gtest.h>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/net/io/yaml_reader.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "net_text.hpp"
#include "test_paths.hpp"

namespace cellnet::net {
namespace {

using test::problems_of;

const char* const GUARDED = R"(net: guarded
places:
  - {id: free, tokens: 1, mutex: true}
  - {id: idle, tokens: 1}
  - id: write
    action: {device: traj, command: WRITE}
  - done
transitions:
  - {id: p, in: [idle, free], out: [write]}
  - {id: v, in: [write], out: [free, done]}
variables:
  - {name: subgoal, doubles: 2, mutex: free}
  - {name: part_pose, doubles: 4, writer: vision}
)";

TEST(SharedVariables, DeclaredVariablesAreReadWithTheirGuard) {
  const Net sut = test::net_from_text(GUARDED);
  ASSERT_EQ(sut.variables.size(), 2U);
  EXPECT_EQ(sut.variables[0].name, "subgoal");
  EXPECT_EQ(sut.variables[0].doubles, 2U);
  EXPECT_EQ(sut.variables[0].mutex, "free");
  EXPECT_EQ(sut.variables[1].writer, "vision");
  EXPECT_EQ(sut.variables[1].where.line, 13);
}

TEST(SharedVariables, CompiledTransitionsGrantAndClearTheHolder) {
  const auto sut = test::compile_text(GUARDED);
  ASSERT_EQ(sut->variables.size(), 2U);
  EXPECT_EQ(sut->variables[0].mutex_place, sut->find_place("free"));
  EXPECT_EQ(sut->variables[1].mutex_place, -1);
  const auto p = static_cast<std::size_t>(sut->find_transition("p"));
  const auto v = static_cast<std::size_t>(sut->find_transition("v"));
  ASSERT_EQ(sut->handovers[p].size(), 1U);
  EXPECT_EQ(sut->handovers[p][0].variable, 0U);
  EXPECT_EQ(sut->handovers[p][0].action, sut->place_action[static_cast<std::size_t>(sut->find_place("write"))]);
  ASSERT_EQ(sut->handovers[v].size(), 1U);
  EXPECT_EQ(sut->handovers[v][0].action, -1);
}

TEST(SharedVariables, UnknownMutexPlaceIsRefusedWithItsLine) {
  const std::string problems = problems_of(
      "places: [{id: free, tokens: 1, mutex: true}]\ntransitions: []\nvariables:\n  - {name: s, doubles: 2, mutex: fre}\n");
  EXPECT_EQ(problems, "inline.yaml:4:5: shared variable 's': mutex 'fre' is not a place of this net (did you mean "
                      "'free'?)\n");
}

TEST(SharedVariables, MutexPlaceMustBeDeclaredMutex) {
  const std::string problems =
      problems_of("places: [{id: free, tokens: 1}]\ntransitions: []\nvariables:\n  - {name: s, doubles: 2, mutex: free}\n");
  EXPECT_EQ(problems, "inline.yaml:4:5: place 'free' guards shared variable 's' but is not declared `mutex: true`\n");
}

TEST(SharedVariables, SizeAndNameLimitsAndGuardsAreChecked) {
  EXPECT_NE(problems_of("places: []\ntransitions: []\nvariables:\n  - {name: s, doubles: 17, writer: d}\n")
                .find("inline.yaml:4:5: shared variable 's' holds 17 doubles; a variable holds 1 to 16"),
            std::string::npos);
  EXPECT_NE(problems_of("places: []\ntransitions: []\nvariables:\n  - {name: s, doubles: 0, writer: d}\n")
                .find("holds 0 doubles"),
            std::string::npos);
  EXPECT_NE(problems_of("places: []\ntransitions: []\nvariables:\n  - {name: " + std::string(48, 'n') +
                        ", doubles: 1, writer: d}\n")
                .find("is longer than 47 characters"),
            std::string::npos);
  EXPECT_EQ(problems_of("places: []\ntransitions: []\nvariables:\n  - {name: s, doubles: 1}\n"),
            "inline.yaml:4:5: shared variable 's' needs exactly one of `mutex: PLACE` or `writer: DEVICE`\n");
  EXPECT_NE(problems_of("places: []\ntransitions: []\nvariables:\n  - {name: s, doubles: 1, writer: a}\n"
                        "  - {name: s, doubles: 1, writer: b}\n")
                .find("inline.yaml:5:5: duplicate shared variable 's' (first declared at line 4)"),
            std::string::npos);
  EXPECT_NE(problems_of("places: []\ntransitions: []\nvariables:\n  - {name: s, doubles: 1, writer: a, size: 2}\n")
                .find("unknown key 'size' in shared variable"),
            std::string::npos);
}

TEST(SharedVariables, SubnetVariablesAreQualifiedLikeItsPlacesAndFoundByTheirLastPart) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "sub.yaml", R"(interface: {entry: [go], exit: [go]}
places:
  - {id: go}
  - {id: free, tokens: 1, mutex: true}
transitions: []
variables:
  - {name: subgoal, doubles: 2, mutex: free}
)");
  auto loaded = load_net(test::write_file(dir, "top.yaml", R"(places:
  - {id: a, subnet: sub.yaml}
  - {id: b, subnet: sub.yaml}
  - {id: c, subnet: sub.yaml}
transitions: []
variables:
  - {name: location, doubles: 3, writer: d}
)"));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  const auto sut = compile(*loaded.net);
  ASSERT_EQ(sut->variables.size(), 4U);
  const auto a = sut->find_variable("a/subgoal");
  ASSERT_GE(a, 0);
  EXPECT_EQ(sut->variables[static_cast<std::size_t>(a)].mutex_place, sut->find_place("a/free"));
  EXPECT_EQ(sut->find_variable("subgoal"), -1);  // three subnets: ambiguous, the device must qualify it
  EXPECT_EQ(sut->find_variable("location"), 0);
  EXPECT_EQ(sut->find_variable("ocation"), -1);  // a suffix counts only after a '/'
}

TEST(SharedVariables, YamlExportKeepsTheVariables) {
  const Net net = test::net_from_text(GUARDED);
  auto again = parse_net_yaml(to_yaml(net, "out.yaml"), "out.yaml");
  ASSERT_TRUE(again.ok()) << again.diagnostics.to_string();
  ASSERT_EQ(again.net->variables.size(), 2U);
  EXPECT_EQ(again.net->variables[0].mutex, "free");
  EXPECT_EQ(again.net->variables[1].writer, "vision");
  EXPECT_EQ(again.net->variables[1].doubles, 4U);
}

TEST(SharedVariables, TheMovementToStationSubnetSharesSubgoalAndLocation) {
  auto loaded = load_net(test::source_path("nets/carrying.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  const auto sut = compile(*loaded.net);
  const auto subgoal = sut->find_variable("subgoal");
  const auto location = sut->find_variable("location");
  ASSERT_GE(subgoal, 0);
  ASSERT_GE(location, 0);
  EXPECT_EQ(sut->variables[static_cast<std::size_t>(subgoal)].name, "to_station/subgoal");
  EXPECT_EQ(sut->variables[static_cast<std::size_t>(location)].mutex_place, sut->find_place("to_station/location_free"));
  EXPECT_EQ(sut->variables[static_cast<std::size_t>(sut->find_variable("part_pose"))].writer, "vision");
}

}  // namespace
}  // namespace cellnet::net
