// SPDX-License-Identifier: Apache-2.0
// The engine's side of live operations: forcing and release, carrying a running engine over to a new net
// (hot reload), and what a reload must refuse.
#include <gtest/gtest.h>

#include "cellnet/base/hash.hpp"
#include "cellnet/net/identity.hpp"
#include "cellnet/engine/engine.hpp"
#include "cellnet/runtime/hot_reload.hpp"
#include "engine_events.hpp"
#include "net_text.hpp"

namespace cellnet::runtime {
namespace {

using test::compile_text;

net::PlaceId place(const engine::Engine& e, const std::string& id) { return static_cast<net::PlaceId>(e.net().find_place(id)); }
net::SignalId signal(const engine::Engine& e, const std::string& id) { return static_cast<net::SignalId>(e.net().find_signal(id)); }

using Commands = test::EngineEvents;

const char* const GATED = R"(
places: [{id: a, tokens: 1}, b]
transitions: [{id: t, in: [a], out: [b], permissive: [go]}]
)";

TEST(Forcing, ForcedSignalHoldsAWriteBackAndAppliesItOnRelease) {
  engine::Engine sut(compile_text(GATED));
  const net::SignalId go = signal(sut, "go");
  sut.force(go, false);
  EXPECT_FALSE(sut.set_signal(go, true)) << "held, not applied";
  EXPECT_FALSE(sut.step());
  EXPECT_TRUE(sut.forced(go));
  EXPECT_TRUE(sut.held(go));
  EXPECT_EQ(sut.why(0)[0].kind, engine::Blocker::Kind::FORCED);
  EXPECT_TRUE(sut.release(go));
  EXPECT_TRUE(sut.signal(go));
  EXPECT_TRUE(sut.step());
  EXPECT_FALSE(sut.release(go)) << "nothing left to release";
}

TEST(Forcing, ReleaseWithoutAWriteRestoresTheValueFromBeforeTheForce) {
  engine::Engine sut(compile_text(GATED));
  const net::SignalId go = signal(sut, "go");
  sut.force(go, true);
  EXPECT_TRUE(sut.signal(go));
  sut.release(go);
  EXPECT_FALSE(sut.signal(go));
}

const char* const ACTION = R"(
places:
  - {id: idle, tokens: 1}
  - {id: work, action: {device: arm, command: MOVE, timeout: 5}}
  - done
transitions:
  - {id: go, in: [idle], out: [work]}
  - {id: end, in: [work], out: [done]}
)";

TEST(Forcing, StatusArrivingDuringAForceOfItsDoneSignalFiresOnRelease) {
  engine::Engine sut(compile_text(ACTION));
  Commands commands(sut);
  sut.run();
  ASSERT_EQ(commands.commands(), std::vector<std::string>{"work"});
  const net::SignalId done = signal(sut, "done:work");
  sut.force(done, false);
  EXPECT_TRUE(sut.report_status(place(sut, "work"), engine::CommandStatus::DONE, commands.command_seqs()[0]));
  EXPECT_EQ(sut.run(), 0U);
  sut.release(done);
  EXPECT_EQ(sut.run(), 1U);
  EXPECT_EQ(sut.marking()[place(sut, "done")], 1U);
}

TEST(EngineStart, ActionPlaceMarkedInTheInitialMarkingIsAnnouncedOnTheFirstStep) {
  engine::Engine sut(compile_text(R"(
places: [{id: work, tokens: 1, action: {device: arm, command: MOVE}}, done]
transitions: [{id: end, in: [work], out: [done]}]
)"));
  Commands commands(sut);
  sut.run();
  EXPECT_EQ(commands.commands(), std::vector<std::string>{"work"});
  EXPECT_EQ(commands.command_seqs(), std::vector<std::uint64_t>{sut.running_command(place(sut, "work"))});
}

const char* const ACTION_RENAMED = R"(
places:
  - {id: idle, tokens: 1}
  - {id: work, action: {device: arm, command: MOVE, timeout: 5}}
  - landed
  - done
transitions:
  - {id: arrive, in: [work], out: [landed]}
  - {id: go, in: [idle], out: [work]}
)";

TEST(Reload, MarkingAndRunningCommandCarryOverByNameAndTheEndFiresTheNewTransition) {
  engine::Engine old(compile_text(ACTION));
  Commands first(old);
  old.run();
  ASSERT_EQ(first.commands().size(), 1U);
  const auto next_net = compile_text(ACTION_RENAMED);
  EXPECT_TRUE(reload_refusals(old, *next_net).empty());
  engine::Engine sut(next_net, old);
  Commands second(sut);
  EXPECT_EQ(sut.marking()[place(sut, "work")], 1U);
  EXPECT_EQ(sut.marking()[place(sut, "idle")], 0U) << "carried, not the new file's initial token";
  EXPECT_EQ(sut.running_command(place(sut, "work")), first.command_seqs()[0]);
  EXPECT_EQ(sut.firings(), old.firings());
  EXPECT_EQ(sut.run(), 0U);
  EXPECT_TRUE(second.commands().empty()) << "a carried command is not sent again";
  EXPECT_TRUE(sut.report_status(place(sut, "work"), engine::CommandStatus::DONE, first.command_seqs()[0]));
  EXPECT_EQ(sut.run(), 1U);
  EXPECT_EQ(sut.marking()[place(sut, "landed")], 1U);
}

TEST(Reload, CommandTheOldEngineNeverAnnouncedIsAnnouncedByTheNewOne) {
  const char* const marked = R"(
places: [{id: work, tokens: 1, action: {device: arm, command: MOVE}}, done]
transitions: [{id: end, in: [work], out: [done]}]
)";
  engine::Engine old(compile_text(marked));  // reloaded before it ever stepped
  engine::Engine sut(compile_text(marked), old);
  Commands commands(sut);
  sut.run();
  EXPECT_EQ(commands.commands(), std::vector<std::string>{"work"});
}

TEST(Reload, TimeoutOfACarriedCommandStillRaisesItsAlarm) {
  engine::Engine old(compile_text(ACTION));
  old.run();
  engine::Engine sut(compile_text(ACTION_RENAMED), old);
  sut.advance_time(6);
  EXPECT_TRUE(sut.signal(signal(sut, "timeout:work")));
}

TEST(Reload, RefusalsNameTheMarkedPlaceTheRunningActionAndTheForcedSignal) {
  engine::Engine old(compile_text(ACTION));
  old.force(static_cast<net::SignalId>(old.net().find_signal("done:work")), false);
  old.run();
  const auto unbound = compile_text(R"(
places: [idle, work, done]
transitions: [{id: go, in: [idle], out: [work]}, {id: end, in: [work], out: [done]}]
)");
  const auto refusals = reload_refusals(old, *unbound);
  ASSERT_EQ(refusals.size(), 2U);
  EXPECT_NE(refusals[0].find("place 'work' runs command MOVE on device 'arm' and is no action place"),
            std::string::npos)
      << refusals[0];
  EXPECT_NE(refusals[1].find("signal 'done:work' is forced"), std::string::npos) << refusals[1];
  const auto other_device = compile_text(R"(
places: [idle, {id: work, action: {device: hand, command: MOVE}}, done]
transitions: [{id: go, in: [idle], out: [work]}, {id: end, in: [work], out: [done]}]
)");
  EXPECT_NE(reload_refusals(old, *other_device)[0].find("binds it to device 'hand'"), std::string::npos);
  const auto without = compile_text(R"(
places: [{id: idle, tokens: 1}, done]
transitions: [{id: go, in: [idle], out: [done]}]
)");
  EXPECT_NE(reload_refusals(old, *without)[0].find("place 'work' holds 1 token(s) and the new net has no place"),
            std::string::npos);
}

TEST(Reload, AnalysisRefusesAReachableDeadlockWithItsWitness) {
  const auto dead = compile_text(R"(
places: [{id: a, tokens: 1}, b]
transitions: [{id: t, in: [a], out: [b]}]
)");
  const auto verdict = analyse_for_reload(*dead, 1000);
  ASSERT_EQ(verdict.refusals.size(), 1U);
  EXPECT_EQ(verdict.refusals[0], "the new net can reach a deadlock: marking b, after t");
  const auto cycle = compile_text(R"(
places: [{id: a, tokens: 1}, b]
transitions: [{id: t, in: [a], out: [b]}, {id: u, in: [b], out: [a]}]
)");
  EXPECT_TRUE(analyse_for_reload(*cycle, 1000).refusals.empty());
}

TEST(Reload, AnalysisRefusesANetThatBreaksItsProperty) {
  const std::string text = R"(
places: [{id: a, tokens: 1}, b]
transitions: [{id: t, in: [a], out: [b]}, {id: u, in: [b], out: [a]}]
properties:
  - {name: never_b, never: "b"}
  - {name: one_token, always: "a + b == 1"}
)";
  const auto net = test::net_from_text(text);
  const auto compiled = net::compile(net);
  base::Diagnostics problems;
  auto properties = net::bind_properties(net, *compiled, problems);
  ASSERT_TRUE(problems.ok()) << problems.to_string();
  const auto verdict = analyse_for_reload(*compiled, 1000, std::move(properties));
  ASSERT_EQ(verdict.refusals.size(), 1U);
  EXPECT_EQ(verdict.refusals[0], "the new net breaks its property 'never_b' (never): marking b, after t");
}

TEST(Reload, ContentHashIgnoresFormattingButNotContent) {
  const auto a = test::net_from_text("places: [{id: a, tokens: 1}, b]\ntransitions: [{id: t, in: [a], out: [b]}]\n");
  const auto b = test::net_from_text(
      "# the same net\nplaces:\n  - {id: a, tokens: 1}\n  - b\ntransitions:\n  - {id: t, in: [a], out: [b]}\n");
  const auto c = test::net_from_text("places: [{id: a, tokens: 1}, b]\ntransitions: [{id: u, in: [a], out: [b]}]\n");
  EXPECT_EQ(net::content_hash(a), net::content_hash(b));
  EXPECT_NE(net::content_hash(a), net::content_hash(c));
  EXPECT_EQ(base::to_hex(0x1234).size(), 16U);
}

}  // namespace
}  // namespace cellnet::runtime
