// SPDX-License-Identifier: Apache-2.0
// The handled/unhandled rule of alarms (paper Fig. 19), judged on a net alone.
#include <gtest/gtest.h>

#include "net_text.hpp"
#include "supervisor/alarm_handling.hpp"

namespace cellnet::runtime::detail {
namespace {

const char* const ALARMS = R"(
places:
  - {id: idle, tokens: 1}
  - id: grasp
    action: {device: arm, command: GRASP, timeout: 5}
  - id: move
    action: {device: mobile, command: MOVE, timeout: 5}
    on_alarm: stop_cell
  - id: wait
    action: {device: timer, command: wait, timeout: 1, alarm: too_slow}
    on_alarm: net
  - id: check
    action: {device: vision, command: CHECK}
  - {id: retry}
  - {id: done}
transitions:
  - {id: go, in: [idle], out: [grasp, move, wait, check]}
  - {id: slipped, in: [grasp], out: [retry], permissive: ["failed:grasp"]}
  - {id: lost, in: [move], out: [retry], permissive: ["failed:move"]}
  - {id: guarded, in: [check], out: [done], inhibitive: ["failed:check"]}
)";

TEST(AlarmHandling, AnAlarmWithABranchInTheNetIsProcessedByTheNet) {
  const auto sut = test::compile_text(ALARMS);
  const auto handling = judge_alarm(*sut, "failed:grasp", "grasp");
  EXPECT_FALSE(handling.stop_cell);
  EXPECT_EQ(handling.reason, "the net processes it (transition slipped)");
}

TEST(AlarmHandling, AnAlarmNoTransitionHasAsPermissiveGateStopsTheCell) {
  const auto sut = test::compile_text(ALARMS);
  EXPECT_TRUE(judge_alarm(*sut, "timeout:grasp", "grasp").stop_cell);
  // An inhibitive gate is no branch for the alarm: it only keeps a transition from firing.
  const auto handling = judge_alarm(*sut, "failed:check", "check");
  EXPECT_TRUE(handling.stop_cell);
  EXPECT_EQ(handling.reason, "no transition of the net handles it");
}

TEST(AlarmHandling, OnAlarmOfThePlaceOverridesTheDefault) {
  const auto sut = test::compile_text(ALARMS);
  // stop_cell although `lost` handles failed:move.
  const auto stop = judge_alarm(*sut, "failed:move", "move");
  EXPECT_TRUE(stop.stop_cell);
  EXPECT_EQ(stop.reason, "on_alarm: stop_cell of place move");
  // net although no transition handles the action's own alarm signal.
  const auto net = judge_alarm(*sut, "too_slow", "wait");
  EXPECT_FALSE(net.stop_cell);
  EXPECT_EQ(net.reason, "the net processes it (on_alarm: net of place wait)");
}

TEST(AlarmHandling, BadOnAlarmIsRefusedWithItsLine) {
  EXPECT_EQ(test::problems_of("places:\n  - {id: a, tokens: 1, on_alarm: stop_cell}\n  - b\n"
                              "transitions:\n  - {id: t, in: [a], out: [b]}\n"),
            "inline.yaml:2:34: `on_alarm` on place 'a', which has no `action`: only an action place raises "
            "alarms (failed:, timeout:)\n");
  EXPECT_EQ(test::problems_of("places:\n  - {id: a, tokens: 1, action: {device: d, command: C}, on_alarm: halt}\n"
                              "  - b\ntransitions:\n  - {id: t, in: [a], out: [b]}\n"),
            "inline.yaml:2:67: unknown `on_alarm` 'halt' (expected net or stop_cell)\n");
}

}  // namespace
}  // namespace cellnet::runtime::detail
