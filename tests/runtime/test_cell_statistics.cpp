// SPDX-License-Identifier: Apache-2.0
// The statistics unit: activity durations, utilisation, firings and cycle time from events whose times are known.
#include <gtest/gtest.h>

#include <sstream>

#include "cellnet/runtime/cell_statistics.hpp"
#include "net_text.hpp"

namespace cellnet::runtime {
namespace {

using nlohmann::json;

const json& entry(const json& list, const char* key, const std::string& name) {
  for (const auto& e : list) {
    if (e[key] == name) return e;
  }
  static const json none;
  ADD_FAILURE() << "no " << key << " " << name << " in " << list.dump();
  return none;
}

TEST(DurationFigures, MeanMinMaxAndNearestRankP95) {
  std::vector<double> durations;
  for (int i = 1; i <= 20; ++i) durations.push_back(i);
  const auto sut = DurationFigures::of(durations);
  EXPECT_EQ(sut.count, 20U);
  EXPECT_DOUBLE_EQ(sut.mean_s, 10.5);
  EXPECT_DOUBLE_EQ(sut.min_s, 1);
  EXPECT_DOUBLE_EQ(sut.max_s, 20);
  EXPECT_DOUBLE_EQ(sut.p95_s, 19);  // the 19th of 20: 95 % do not exceed it
  EXPECT_DOUBLE_EQ(DurationFigures::of({4.0}).p95_s, 4.0);
  EXPECT_EQ(DurationFigures::of({}).count, 0U);
}

TEST(CellStatistics, ActionDurationsRunFromTheCommandToItsEnd) {
  CellStatistics sut;
  sut.command_started("move", "arm", 1, 0.0);
  sut.command_ended("move", 1, 2.0);
  sut.command_started("move", "arm", 2, 3.0);
  sut.command_ended("move", 2, 7.0);
  sut.command_ended("move", 99, 8.0);  // a status for another command is not this place's
  const json j = sut.to_json(10.0);
  const json& move = entry(j["places"], "place", "move");
  EXPECT_EQ(move["count"], 2);
  EXPECT_DOUBLE_EQ(move["mean_s"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(move["min_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(move["max_s"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(move["p95_s"].get<double>(), 4.0);
  EXPECT_EQ(move["device"], "arm");
  EXPECT_FALSE(move["running"].get<bool>());
}

TEST(CellStatistics, DeviceIsBusyWhileAnyOfItsCommandsRuns) {
  CellStatistics sut;
  // Two places of one device overlap from 1 to 2: busy 0..3 once, not 2 + 2.
  sut.command_started("a", "mobile", 1, 0.0);
  sut.command_started("b", "mobile", 2, 1.0);
  sut.command_ended("a", 1, 2.0);
  sut.command_ended("b", 2, 3.0);
  sut.command_started("c", "arm", 3, 5.0);  // still running at 10
  const json j = sut.to_json(10.0);
  EXPECT_DOUBLE_EQ(j["from_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["to_s"].get<double>(), 10.0);
  const json& mobile = entry(j["devices"], "device", "mobile");
  EXPECT_EQ(mobile["commands"], 2);
  EXPECT_DOUBLE_EQ(mobile["busy_s"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(mobile["idle_s"].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(mobile["utilisation"].get<double>(), 0.3);
  const json& arm = entry(j["devices"], "device", "arm");
  EXPECT_DOUBLE_EQ(arm["busy_s"].get<double>(), 5.0);  // the running command counts up to now
  EXPECT_TRUE(entry(j["places"], "place", "c")["running"].get<bool>());
}

TEST(CellStatistics, CycleTimeIsTheTimeBetweenSuccessiveFiringsOfTheCycleTransition) {
  CellStatistics sut("deliver");
  for (const double t : {5.0, 9.0, 15.0, 19.0}) {
    sut.fired("deliver", t);
    sut.fired("other", t + 0.5);
  }
  const json j = sut.to_json(0);
  EXPECT_DOUBLE_EQ(j["to_s"].get<double>(), 19.5);  // the last event, though `now` was given as 0
  EXPECT_EQ(entry(j["transitions"], "transition", "deliver")["firings"], 4);
  EXPECT_EQ(entry(j["transitions"], "transition", "other")["firings"], 4);
  const json& cycle = j["cycle"];
  EXPECT_EQ(cycle["transition"], "deliver");
  EXPECT_EQ(cycle["firings"], 4);
  EXPECT_EQ(cycle["count"], 3);
  EXPECT_DOUBLE_EQ(cycle["mean_s"].get<double>(), 14.0 / 3);
  EXPECT_DOUBLE_EQ(cycle["min_s"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(cycle["max_s"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(cycle["first_s"].get<double>(), 5.0);
  std::ostringstream summary;
  sut.print_summary(summary);
  EXPECT_EQ(summary.str(),
            "summary: cycle deliver: 4 firings, 4.67 s per cycle on the cell clock (mean of 3; min 4.00 s, max 6.00 s)\n");
  EXPECT_TRUE(CellStatistics().to_json(0)["cycle"].is_null());
}

TEST(CellStatistics, LiveEventsOfANetCountLikeNamedOnesAndSurviveACopy) {
  const auto net = test::compile_text(R"(net: n
cycle: back
places:
  - {id: idle, tokens: 1}
  - {id: work, action: {device: arm, command: GO}}
transitions:
  - {id: go, in: [idle], out: [work]}
  - {id: back, in: [work], out: [idle]}
)");
  ASSERT_NE(net, nullptr);
  ASSERT_EQ(cycle_of(*net), "back");
  CellStatistics sut(cycle_of(*net));
  sut.use_net(*net);
  const auto go = static_cast<net::TransitionId>(0);
  const auto back = static_cast<net::TransitionId>(1);
  const net::PlaceId work = 1;
  sut.record(engine::FiringEvent{go, 1, 0.0});
  sut.record(engine::CommandEvent{work, 0, 1, 0.0});
  sut.record(engine::StatusEvent{work, 1, engine::CommandStatus::DONE, 1.5});
  sut.record(engine::FiringEvent{back, 2, 1.5});
  CellStatistics copy = sut;  // the copy resolves ids into its own figures
  for (CellStatistics* s : {&sut, &copy}) {
    s->record(engine::FiringEvent{go, 3, 2.0});
    s->record(engine::CommandEvent{work, 0, 2, 2.0});
    s->record(engine::StatusEvent{work, 2, engine::CommandStatus::FAILED, 4.5});
    s->record(engine::FiringEvent{back, 4, 4.5});
    const json j = s->to_json(5.0);
    const json& place = entry(j["places"], "place", "work");
    EXPECT_EQ(place["count"], 2);
    EXPECT_DOUBLE_EQ(place["max_s"].get<double>(), 2.5);
    EXPECT_EQ(entry(j["transitions"], "transition", "go")["firings"], 2);
    EXPECT_DOUBLE_EQ(j["cycle"]["mean_s"].get<double>(), 3.0);
    EXPECT_DOUBLE_EQ(entry(j["devices"], "device", "arm")["busy_s"].get<double>(), 4.0);
  }
}

}  // namespace
}  // namespace cellnet::runtime
