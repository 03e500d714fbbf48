// SPDX-License-Identifier: Apache-2.0
// Every validation error a user can cause, with its message and its line and column.
#include <gtest/gtest.h>

#include "cellnet/net/load.hpp"
#include "net_text.hpp"
#include "test_paths.hpp"

namespace cellnet::net {
namespace {

using test::problems_of;

/// The one diagnostic expected, as `inline.yaml:LINE:COL: message`; the test fails if there are others.
void expect_single(const std::string& yaml, const std::string& where, const std::string& message_part) {
  const std::string problems = problems_of(yaml);
  EXPECT_EQ(std::count(problems.begin(), problems.end(), '\n'), 1) << problems;
  EXPECT_EQ(problems.rfind("inline.yaml:" + where + ": ", 0), 0U) << problems;
  EXPECT_NE(problems.find(message_part), std::string::npos) << problems;
}

TEST(NetValidation, ValidNetHasNoProblems) {
  EXPECT_EQ(problems_of("places: [{id: a, tokens: 1}, b]\ntransitions: [{id: t, in: [a], out: [b]}]\n"), "");
}

TEST(NetValidation, UnknownPlaceInAnArcIsReportedWithASuggestion) {
  expect_single("places: [grasp, b]\ntransitions:\n  - {id: t, in: [grsap], out: [b]}\n", "3:18",
                "transition 't' input 'grsap' is not a place of this net (did you mean 'grasp'?)");
}

TEST(NetValidation, DuplicatePlaceIdNamesTheFirstDefinition) {
  expect_single("places:\n  - a\n  - a\ntransitions: []\n", "3:5", "duplicate place id 'a' (first defined at line 2)");
}

TEST(NetValidation, DuplicateTransitionIdIsRefused) {
  expect_single("places: [a]\ntransitions:\n  - {id: t, in: [a]}\n  - {id: t, out: [a]}\n", "4:5",
                "duplicate transition id 't'");
}

TEST(NetValidation, WeightOtherThanOneIsRefusedInACeNet) {
  expect_single("places: [a, b]\ntransitions: [{id: t, in: [{place: a, weight: 2}], out: [b]}]\n", "2:28",
                "arc weight 2 on transition 't' input 'a': a ce net has weights 1 only");
}

TEST(NetValidation, WeightOtherThanOneIsAcceptedInAPtNet) {
  EXPECT_EQ(problems_of("semantics: pt\nplaces: [a, b]\ntransitions: [{id: t, in: [{place: a, weight: 2}], out: [b]}]\n"),
            "");
}

TEST(NetValidation, ZeroWeightIsRefusedEverywhere) {
  expect_single("semantics: pt\nplaces: [a, b]\ntransitions: [{id: t, in: [{place: a, weight: 0}], out: [b]}]\n",
                "3:28", "arc weight 0");
}

TEST(NetValidation, SelfLoopInACeNetMustBeDeclaredARead) {
  expect_single("places: [{id: a, tokens: 1}, b]\ntransitions:\n  - {id: t, in: [a, b], out: [a]}\n", "3:31",
                "place 'a' is both input and output of transition 't'; in a ce net declare it under `read:`");
}

TEST(NetValidation, InitialTokensAboveCapacityAreRefused) {
  expect_single("places:\n  - {id: r, tokens: 3, capacity: 2}\ntransitions: []\n", "2:5",
                "place 'r' starts with 3 tokens, above its capacity 2");
}

TEST(NetValidation, GateThatIsNotASignalNameIsRefused) {
  expect_single("places: [a]\ntransitions: [{id: t, in: [a], permissive: [\"two words\"]}]\n", "2:45",
                "permissive gate 'two words' of transition 't' is not a signal name");
}

TEST(NetValidation, PlaceGateMustNameAPlace) {
  expect_single("places: [a]\ntransitions: [{id: t, in: [a], inhibitive: [\"place:nowhere\"]}]\n", "2:45",
                "inhibitive gate 'place:nowhere': place 'nowhere' is not a place of this net");
}

TEST(NetValidation, StatusGateMustNameAnActionPlace) {
  expect_single("places: [a, b]\ntransitions: [{id: t, in: [a], permissive: [\"done:b\"]}]\n", "2:45",
                "gate 'done:b' needs 'b' to be an action place");
}

TEST(NetValidation, UnknownKeyIsReportedWithASuggestion) {
  expect_single("places:\n  - {id: a, toknes: 1}\ntransitions: []\n", "2:13",
                "unknown key 'toknes' in place (did you mean 'tokens'?)");
}

TEST(NetValidation, NonNumericTokensAreRefused) {
  expect_single("places:\n  - {id: a, tokens: many}\ntransitions: []\n", "2:21",
                "`tokens` must be a whole number");
}

TEST(NetValidation, UnknownSemanticsIsRefused) {
  expect_single("semantics: colored\nplaces: []\ntransitions: []\n", "1:12", "unknown semantics 'colored'");
}

TEST(NetValidation, UnknownArbitrationPolicyIsRefused) {
  expect_single("arbitration: {policy: fastest}\nplaces: []\ntransitions: []\n", "1:23",
                "unknown arbitration policy 'fastest'");
}

TEST(NetValidation, ActionPlaceMustBeACondition) {
  expect_single("places:\n  - {id: a, capacity: 2, action: {device: arm, command: MOVE}}\ntransitions: []\n", "2:5",
                "action place 'a' must be a condition (capacity 1)");
}

TEST(NetValidation, ActionWithoutDeviceIsRefused) {
  expect_single("places:\n  - {id: a, action: {command: MOVE}}\ntransitions: []\n", "2:21", "`action` needs a `device`");
}

TEST(NetValidation, NegativeTimeoutIsRefused) {
  expect_single("places:\n  - {id: a, action: {device: arm, command: MOVE, timeout: -1}}\ntransitions: []\n", "2:59",
                "`timeout` must be a positive number of seconds");
}

TEST(NetValidation, YamlSyntaxErrorHasItsPosition) {
  const std::string problems = problems_of("places: [a, b\ntransitions: []\n");
  EXPECT_EQ(problems.rfind("inline.yaml:", 0), 0U) << problems;
  EXPECT_NE(problems.find("YAML:"), std::string::npos) << problems;
}

TEST(NetValidation, EveryErrorIsReportedAtOnce) {
  const std::string problems = problems_of(R"(places:
  - {id: p, tokens: 2}
  - {id: p}
transitions:
  - {id: t, in: [x], out: [y]}
)");
  EXPECT_EQ(std::count(problems.begin(), problems.end(), '\n'), 4) << problems;
}

TEST(NetValidation, EmptyFileIsRefused) {
  expect_single("", "1:1", "the file is empty");
}

TEST(NetValidation, MissingFileIsRefused) {
  auto result = load_net("/nonexistent/net.yaml");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.to_string(), "/nonexistent/net.yaml: cannot open the net file\n");
}

}  // namespace
}  // namespace cellnet::net

namespace cellnet::net {
namespace {

TEST(NetValidation, CycleNamesATransitionOfTheNet) {
  const auto net = test::compile_text("cycle: t\nplaces: [{id: a, tokens: 1}, b]\ntransitions: [{id: t, in: [a], out: [b]}]\n");
  EXPECT_EQ(net->cycle, 0);
  EXPECT_EQ(test::compile_text("places: [a]\ntransitions: []\n")->cycle, -1);
}

TEST(NetValidation, CycleThatIsNoTransitionIsRefusedWithASuggestion) {
  expect_single("cycle: bak\nplaces: [{id: a, tokens: 1}, b]\ntransitions: [{id: back, in: [a], out: [b]}]\n", "1:8",
                "`cycle` names 'bak', which is not a transition of this net (did you mean 'back'?)");
  expect_single("cycle: [a]\nplaces: [a]\ntransitions: []\n", "1:8", "`cycle` (the id of a transition)");
  expect_single("interface: {entry: [a], exit: [a]}\ncycle: t\nplaces: [a]\ntransitions: [{id: t, in: [a]}]\n", "2:8",
                "`cycle` belongs to the top-level net, not to a subnet");
}

TEST(NetValidation, CycleMayNameATransitionInsideAMacroPlace) {
  const auto dir = test::scratch_dir();
  test::write_file(dir, "sub.yaml", "interface: {entry: [s], exit: [e]}\nplaces: [s, e]\ntransitions: [{id: t, in: [s], out: [e]}]\n");
  const auto top = test::write_file(dir, "top.yaml",
                                    "cycle: m/t\nplaces: [{id: a, tokens: 1}, {id: m, subnet: sub.yaml}, b]\n"
                                    "transitions: [{id: in, in: [a], out: [m]}, {id: out, in: [m], out: [b]}]\n");
  const auto loaded = load_net(top);
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  EXPECT_EQ(compile(*loaded.net)->transition_ids[static_cast<std::size_t>(compile(*loaded.net)->cycle)], "m/t");
  test::write_file(dir, "top2.yaml", "cycle: m/x\nplaces: [{id: a, tokens: 1}, {id: m, subnet: sub.yaml}, b]\n"
                                     "transitions: [{id: in, in: [a], out: [m]}, {id: out, in: [m], out: [b]}]\n");
  const auto refused = load_net((dir / "top2.yaml").string());
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.diagnostics.to_string().find("top2.yaml:1:8: `cycle` names 'm/x'"), std::string::npos)
      << refused.diagnostics.to_string();
}

}  // namespace
}  // namespace cellnet::net
