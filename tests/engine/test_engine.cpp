// SPDX-License-Identifier: Apache-2.0
// The enabling rule (paper eq. 1 with capacities), firing (eq. 2), event-driven re-testing and arbitration.
#include "cellnet/engine/engine.hpp"

#include <gtest/gtest.h>

#include "engine_events.hpp"
#include "net_text.hpp"

namespace cellnet::engine {
namespace {

using test::compile_text;

net::PlaceId place(const Engine& e, const std::string& id) { return static_cast<net::PlaceId>(e.net().find_place(id)); }
net::TransitionId transition(const Engine& e, const std::string& id) {
  return static_cast<net::TransitionId>(e.net().find_transition(id));
}
net::SignalId signal(const Engine& e, const std::string& id) { return static_cast<net::SignalId>(e.net().find_signal(id)); }

using Recorder = test::EngineEvents;

const char* const SIMPLE = R"(
places: [{id: a, tokens: 1}, b]
transitions:
  - {id: t, in: [a], out: [b]}
)";

TEST(EnablingRule, TransitionIsEnabledWhenInputMarkedAndOutputEmpty) {
  Engine sut(compile_text(SIMPLE));
  EXPECT_TRUE(sut.enabled(transition(sut, "t")));
}

TEST(EnablingRule, TransitionIsNotEnabledWhenAnInputIsEmpty) {
  Engine sut(compile_text(R"(
places: [{id: a, tokens: 1}, c, b]
transitions: [{id: t, in: [a, c], out: [b]}]
)"));
  EXPECT_FALSE(sut.enabled(transition(sut, "t")));
  const auto why = sut.why(transition(sut, "t"));
  ASSERT_EQ(why.size(), 1U);
  EXPECT_EQ(why[0].kind, Blocker::Kind::INPUT_EMPTY);
  EXPECT_NE(why[0].text.find("'c'"), std::string::npos);
}

TEST(EnablingRule, FireIsRefusedWhenAnOutputPlaceIsMarked) {
  Engine sut(compile_text(R"(
places: [{id: a, tokens: 1}, {id: b, tokens: 1}]
transitions: [{id: t, in: [a], out: [b]}]
)"));
  EXPECT_FALSE(sut.enabled(transition(sut, "t")));
  EXPECT_FALSE(sut.step());
  EXPECT_EQ(sut.why(transition(sut, "t"))[0].kind, Blocker::Kind::OUTPUT_FULL);
}

TEST(EnablingRule, ResourcePlaceAcceptsTokensUpToItsCapacity) {
  Engine sut(compile_text(R"(
places: [{id: a, tokens: 3, capacity: 3}, {id: r, capacity: 2}]
transitions: [{id: t, in: [a], out: [r]}]
)"));
  EXPECT_EQ(sut.run(), 2U);
  EXPECT_EQ(sut.marking()[place(sut, "r")], 2U);
  EXPECT_EQ(sut.marking()[place(sut, "a")], 1U);
}

TEST(EnablingRule, PtSemanticsIgnoresCapacities) {
  Engine sut(compile_text(R"(
semantics: pt
places: [{id: a, tokens: 3}, {id: b, tokens: 1}]
transitions: [{id: t, in: [a], out: [b]}]
)"));
  EXPECT_EQ(sut.run(), 3U);
  EXPECT_EQ(sut.marking()[place(sut, "b")], 4U);
}

TEST(EnablingRule, WeightedInputNeedsThatManyTokens) {
  Engine sut(compile_text(R"(
semantics: pt
places: [{id: a, tokens: 1}, b]
transitions: [{id: t, in: [{place: a, weight: 2}], out: [{place: b, weight: 3}]}]
)"));
  EXPECT_FALSE(sut.enabled(transition(sut, "t")));
}

TEST(FiringRule, WeightsRemoveAndAddTheirCounts) {
  Engine sut(compile_text(R"(
semantics: pt
places: [{id: a, tokens: 5}, b]
transitions: [{id: t, in: [{place: a, weight: 2}], out: [{place: b, weight: 3}]}]
)"));
  EXPECT_EQ(sut.run(), 2U);
  EXPECT_EQ(sut.marking()[place(sut, "a")], 1U);
  EXPECT_EQ(sut.marking()[place(sut, "b")], 6U);
}

TEST(EnablingRule, ReadArcNeedsATokenAndKeepsIt) {
  Engine sut(compile_text(R"(
places: [{id: a, tokens: 1}, {id: r}, b]
transitions: [{id: t, in: [a], out: [b], read: [r]}]
)"));
  EXPECT_FALSE(sut.enabled(transition(sut, "t")));
  EXPECT_EQ(sut.why(transition(sut, "t"))[0].kind, Blocker::Kind::READ_EMPTY);
}

TEST(FiringRule, ReadArcPlaceStaysMarkedAfterFiring) {
  Engine sut(compile_text(R"(
places: [{id: a, tokens: 1}, {id: r, tokens: 1}, b]
transitions: [{id: t, in: [a], out: [b], read: [r]}]
)"));
  EXPECT_TRUE(sut.step());
  EXPECT_EQ(sut.marking()[place(sut, "r")], 1U);
  EXPECT_EQ(sut.marking()[place(sut, "b")], 1U);
  EXPECT_EQ(sut.marking()[place(sut, "a")], 0U);
}

TEST(FiringRule, PtSideLoopActsAsReadArc) {
  Engine sut(compile_text(R"(
semantics: pt
places: [{id: a, tokens: 1}, {id: r, tokens: 1}, b]
transitions: [{id: t, in: [a, r], out: [b, r]}]
)"));
  EXPECT_EQ(sut.net().reads[0].size(), 1U);
  EXPECT_TRUE(sut.step());
  EXPECT_EQ(sut.marking()[place(sut, "r")], 1U);
}

const char* const GATED = R"(
places: [{id: a, tokens: 1}, b]
transitions: [{id: t, in: [a], out: [b], permissive: [go], inhibitive: [stop]}]
)";

TEST(EnablingRule, PermissiveGateMustBeTrue) {
  Engine sut(compile_text(GATED));
  EXPECT_FALSE(sut.step());
  EXPECT_EQ(sut.why(transition(sut, "t"))[0].kind, Blocker::Kind::PERMISSIVE_FALSE);
  sut.set_signal(signal(sut, "go"), true);
  EXPECT_TRUE(sut.step());
}

TEST(EnablingRule, InhibitiveGateMustBeFalse) {
  Engine sut(compile_text(GATED));
  sut.set_signal(signal(sut, "go"), true);
  sut.set_signal(signal(sut, "stop"), true);
  EXPECT_FALSE(sut.step());
  EXPECT_EQ(sut.why(transition(sut, "t"))[0].kind, Blocker::Kind::INHIBITIVE_TRUE);
  sut.set_signal(signal(sut, "stop"), false);
  EXPECT_TRUE(sut.step());
}

TEST(EnablingRule, PlaceGateFollowsTheMarkingOfAnotherPlace) {
  Engine sut(compile_text(R"(
places: [{id: a, tokens: 1}, b, {id: other, tokens: 1}, elsewhere]
transitions:
  - {id: t, in: [a], out: [b], permissive: ["place:elsewhere"]}
  - {id: u, in: [other], out: [elsewhere], permissive: [go]}
)"));
  EXPECT_FALSE(sut.step());
  sut.set_signal(signal(sut, "go"), true);
  EXPECT_EQ(sut.run(), 2U);
  EXPECT_EQ(sut.marking()[place(sut, "b")], 1U);
}

TEST(EventDriven, GateChangeReTestsOnlyTheTransitionsItGates) {
  // Each signal gates one transition; raising one fires exactly that one.
  Engine sut(compile_text(R"(
places: [{id: a, tokens: 1}, {id: b, tokens: 1}, x, y]
transitions:
  - {id: ta, in: [a], out: [x], permissive: [sa]}
  - {id: tb, in: [b], out: [y], permissive: [sb]}
)"));
  Recorder rec(sut);
  EXPECT_EQ(sut.run(), 0U);
  EXPECT_EQ(sut.net().signal_touches[signal(sut, "sb")], std::vector<net::TransitionId>{transition(sut, "tb")});
  sut.set_signal(signal(sut, "sb"), true);
  EXPECT_EQ(sut.run(), 1U);
  EXPECT_EQ(rec.fired(), std::vector<std::string>{"tb"});
}

TEST(EventDriven, RunFiresUntilNoTransitionIsEnabled) {
  Engine sut(compile_text(R"(
places: [{id: p0, tokens: 1}, p1, p2, p3]
transitions:
  - {id: t0, in: [p0], out: [p1]}
  - {id: t1, in: [p1], out: [p2]}
  - {id: t2, in: [p2], out: [p3]}
)"));
  EXPECT_EQ(sut.run(), 3U);
  EXPECT_TRUE(sut.quiescent());
  EXPECT_EQ(sut.marking()[place(sut, "p3")], 1U);
}

const char* const CONFLICT = R"(
arbitration: {policy: POLICY, seed: 3}
places: [{id: shared, tokens: 1, capacity: 1}, {id: src, tokens: 0}, left, right, {id: back}]
transitions:
  - {id: take_left, in: [shared], out: [left]}
  - {id: take_right, in: [shared], out: [right]}
  - {id: return_left, in: [left], out: [shared], permissive: [again]}
  - {id: return_right, in: [right], out: [shared], permissive: [again]}
)";

std::string with_policy(const std::string& policy) {
  std::string text = CONFLICT;
  text.replace(text.find("POLICY"), 6, policy);
  return text;
}

std::vector<std::string> winners(Engine& sut, int rounds) {
  Recorder rec(sut);
  std::vector<std::string> out;
  for (int i = 0; i < rounds; ++i) {
    sut.set_signal(signal(sut, "again"), false);
    sut.run(1);
    sut.set_signal(signal(sut, "again"), true);
    sut.run(1);
  }
  for (std::size_t i = 0; i < rec.fired().size(); i += 2) out.push_back(rec.fired()[i]);
  return out;
}

TEST(Arbitration, FirstPolicyTakesTheTransitionListedFirst) {
  Engine sut(compile_text(with_policy("first")));
  EXPECT_EQ(winners(sut, 3), (std::vector<std::string>{"take_left", "take_left", "take_left"}));
}

TEST(Arbitration, PriorityWinsOverThePolicy) {
  std::string text = with_policy("first");
  text.replace(text.find("{id: take_right, in: [shared], out: [right]}"),
               std::string("{id: take_right, in: [shared], out: [right]}").size(),
               "{id: take_right, in: [shared], out: [right], priority: 5}");
  Engine sut(compile_text(text));
  EXPECT_EQ(winners(sut, 2), (std::vector<std::string>{"take_right", "take_right"}));
}

TEST(Arbitration, RoundRobinAlternatesBetweenConflictingTransitions) {
  Engine sut(compile_text(with_policy("round-robin")));
  EXPECT_EQ(winners(sut, 4), (std::vector<std::string>{"take_left", "take_right", "take_left", "take_right"}));
}

TEST(Arbitration, RandomPolicyIsDeterministicForASeedAndTakesBoth) {
  Engine a(compile_text(with_policy("random")));
  Engine b(compile_text(with_policy("random")));
  const auto wa = winners(a, 40);
  EXPECT_EQ(wa, winners(b, 40));
  EXPECT_NE(std::count(wa.begin(), wa.end(), "take_left"), 0);
  EXPECT_NE(std::count(wa.begin(), wa.end(), "take_right"), 0);
}

TEST(Arbitration, ExternalPolicyWaitsForAChoice) {
  Engine sut(compile_text(with_policy("external")));
  EXPECT_FALSE(sut.step());
  EXPECT_EQ(sut.pending_choices().size(), 2U);
  EXPECT_EQ(sut.why(transition(sut, "take_right"))[0].kind, Blocker::Kind::CHOICE_PENDING);
  sut.choose(transition(sut, "take_right"));
  EXPECT_TRUE(sut.step());
  EXPECT_EQ(sut.marking()[place(sut, "right")], 1U);
  EXPECT_TRUE(sut.pending_choices().empty());
}

const char* const ACTION = R"(
places:
  - {id: idle, tokens: 1}
  - {id: move, action: {device: arm, command: MOVE, timeout: 2.0}}
  - parked
  - recovered
transitions:
  - {id: start, in: [idle], out: [move], permissive: [go]}
  - {id: finish, in: [move], out: [parked]}
  - {id: recover, in: [move], out: [recovered], permissive: ["timeout:move"]}
)";

TEST(Actions, MarkingAnActionPlaceSendsItsCommand) {
  Engine sut(compile_text(ACTION));
  Recorder rec(sut);
  sut.set_signal(signal(sut, "go"), true);
  sut.run();
  EXPECT_EQ(rec.commands(), std::vector<std::string>{"move"});
  EXPECT_EQ(sut.running_commands(), std::vector<net::PlaceId>{place(sut, "move")});
}

TEST(Actions, OutputTransitionWaitsForTheEndStatus) {
  Engine sut(compile_text(ACTION));
  sut.set_signal(signal(sut, "go"), true);
  sut.run();
  EXPECT_FALSE(sut.enabled(transition(sut, "finish")));
  EXPECT_TRUE(sut.report_status(place(sut, "move"), CommandStatus::DONE));
  EXPECT_EQ(sut.run(), 1U);
  EXPECT_EQ(sut.marking()[place(sut, "parked")], 1U);
}

TEST(Actions, LateOrRepeatedStatusIsIgnored) {
  Engine sut(compile_text(ACTION));
  sut.set_signal(signal(sut, "go"), true);
  sut.run();
  EXPECT_FALSE(sut.report_status(place(sut, "move"), CommandStatus::DONE, 99));
  EXPECT_TRUE(sut.report_status(place(sut, "move"), CommandStatus::DONE, 1));
  EXPECT_FALSE(sut.report_status(place(sut, "move"), CommandStatus::DONE));
}

TEST(Actions, TimeoutRaisesAnAlarmThatStaysUntilAcknowledged) {
  Engine sut(compile_text(ACTION));
  Recorder rec(sut);
  sut.set_signal(signal(sut, "go"), true);
  sut.run();
  sut.advance_time(1.0);
  EXPECT_TRUE(rec.alarms().empty());
  EXPECT_DOUBLE_EQ(sut.next_deadline(), 1.0);
  sut.advance_time(2.5);
  EXPECT_EQ(rec.alarms(), std::vector<std::string>{"timeout:move"});
  EXPECT_EQ(sut.run(), 1U);
  EXPECT_EQ(sut.marking()[place(sut, "recovered")], 1U);
  EXPECT_TRUE(sut.signal(signal(sut, "timeout:move")));
  EXPECT_TRUE(sut.acknowledge(signal(sut, "timeout:move")));
  EXPECT_FALSE(sut.signal(signal(sut, "timeout:move")));
}

TEST(Actions, FailedStatusRaisesTheFailedSignal) {
  Engine sut(compile_text(R"(
places:
  - {id: idle, tokens: 1}
  - {id: grasp, action: {device: hand, command: GRASP}}
  - held
  - dropped
transitions:
  - {id: start, in: [idle], out: [grasp]}
  - {id: ok, in: [grasp], out: [held]}
  - {id: slip, in: [grasp], out: [dropped], permissive: ["failed:grasp"]}
)"));
  Recorder rec(sut);
  sut.run();
  sut.report_status(place(sut, "grasp"), CommandStatus::FAILED);
  EXPECT_EQ(sut.run(), 1U);
  EXPECT_EQ(sut.marking()[place(sut, "dropped")], 1U);
  EXPECT_EQ(rec.alarms(), std::vector<std::string>{"failed:grasp"});
}

}  // namespace
}  // namespace cellnet::engine
