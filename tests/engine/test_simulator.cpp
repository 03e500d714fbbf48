// SPDX-License-Identifier: Apache-2.0
// The signals script and the discrete-event token game of `cellnet sim`.
#include "cellnet/engine/simulator.hpp"

#include <gtest/gtest.h>

#include "net_text.hpp"

namespace cellnet::engine {
namespace {

TEST(SimScript, EveryDirectiveParses) {
  auto sut = parse_sim_script(
      "# comment\nat 0 set start\nat 1.5 clear start # trailing\nat 2 choose t\nat 3 ack timeout:m\n"
      "at 4 status m failed\nauto * 1\nauto arm.MOVE 2 failed\nnever place:m\non vision.identify #4 clear x\n",
      "s.signals");
  ASSERT_TRUE(sut.diagnostics.ok()) << sut.diagnostics.to_string();
  EXPECT_EQ(sut.script.timed.size(), 5U);
  EXPECT_EQ(sut.script.timed[1].at, 1.5);
  EXPECT_EQ(sut.script.timed[4].status, CommandStatus::FAILED);
  ASSERT_EQ(sut.script.autos.size(), 3U);
  EXPECT_FALSE(sut.script.autos[2].delay.has_value());
  ASSERT_EQ(sut.script.triggers.size(), 1U);
  EXPECT_EQ(sut.script.triggers[0].nth, 4U);
  EXPECT_FALSE(sut.script.triggers[0].set);
}

TEST(SimScript, BadLinesAreReportedWithLineAndColumn) {
  auto sut = parse_sim_script("at soon set x\nauto * fast\nfly away\non x #0 set y\n", "s.signals");
  EXPECT_EQ(sut.diagnostics.to_string(),
            "s.signals:1:4: 'soon' is not a time in seconds (a number >= 0)\n"
            "s.signals:2:8: 'fast' is not a delay in seconds (a number >= 0)\n"
            "s.signals:3:1: unknown line 'fly' (expected at, auto, never or on)\n"
            "s.signals:4:6: '#0' is not an occurrence like #3\n");
}

TEST(SimScript, NamesUnknownToTheNetAreReported) {
  auto net = test::compile_text("places: [{id: a, tokens: 1}, b]\ntransitions: [{id: t, in: [a], out: [b], permissive: [go]}]\n");
  auto sut = parse_sim_script("at 0 set gone\nat 1 choose nothing\n", "s.signals");
  EXPECT_EQ(check_sim_script(sut.script, *net).to_string(),
            "s.signals:1:10: the net has no signal 'gone'\ns.signals:2:13: the net has no transition 'nothing'\n");
}

const char* const CYCLE = R"(
places:
  - {id: idle, tokens: 1}
  - {id: work, action: {device: arm, command: MOVE, timeout: 5}}
  - {id: check, action: {device: vision, command: identify}}
transitions:
  - {id: begin, in: [idle], out: [work], permissive: [start]}
  - {id: next, in: [work], out: [check]}
  - {id: more, in: [check], out: [idle], permissive: [parts]}
  - {id: none, in: [check], out: [idle], inhibitive: [parts]}
)";

class Log final : public SimObserver {
 public:
  explicit Log(const net::CompiledNet& net) : net_(net) {}
  void on_fire(const FiringEvent& e) override { lines.push_back(std::to_string(e.time) + " " + net_.transition_ids[e.transition]); }
  void on_alarm(const AlarmEvent& e) override { lines.push_back(std::to_string(e.time) + " alarm " + net_.signals[e.signal].name); }
  std::vector<std::string> lines;

 private:
  const net::CompiledNet& net_;
};

TEST(Simulator, AutoStatusesEndCommandsAfterTheirDelay) {
  auto net = test::compile_text(CYCLE);
  auto script = parse_sim_script("at 0 set start\nat 0 set parts\nat 5 clear start\nauto * 1\nauto vision 0.5\n", "s");
  ASSERT_TRUE(script.diagnostics.ok());
  Simulator sut(net, script.script, SimOptions{});
  Log log(*net);
  sut.add_observer(&log);
  const SimSummary summary = sut.run();
  EXPECT_EQ(summary.stop_reason, "quiescent");
  // 1.5 s per cycle; cycles start at 0, 1.5, 3, 4.5 while start is set.
  EXPECT_EQ(summary.commands_per_device.at("arm"), 4U);
  EXPECT_EQ(summary.commands_per_device.at("vision"), 4U);
  EXPECT_DOUBLE_EQ(summary.end_time, 6.0);
  EXPECT_EQ(log.lines.front(), std::to_string(0.0) + " begin");
}

TEST(Simulator, TriggerOnTheNthCommandChangesASignal) {
  auto net = test::compile_text(CYCLE);
  auto script = parse_sim_script("at 0 set start\nat 0 set parts\nauto * 1\non vision.identify #2 clear parts\n", "s");
  Simulator sut(net, script.script, SimOptions{});
  Log log(*net);
  sut.add_observer(&log);
  sut.run();
  EXPECT_NE(std::find(log.lines.begin(), log.lines.end(), std::to_string(4.0) + " none"), log.lines.end());
}

TEST(Simulator, NeverEndingCommandRaisesItsTimeoutAlarm) {
  auto net = test::compile_text(CYCLE);
  auto script = parse_sim_script("at 0 set start\nnever arm\n", "s");
  Simulator sut(net, script.script, SimOptions{});
  Log log(*net);
  sut.add_observer(&log);
  const SimSummary summary = sut.run();
  EXPECT_EQ(summary.alarms, 1U);
  EXPECT_EQ(log.lines.back(), std::to_string(5.0) + " alarm timeout:work");
}

TEST(Simulator, StepLimitStopsARunningNet) {
  auto net = test::compile_text(CYCLE);
  auto script = parse_sim_script("at 0 set start\nat 0 set parts\nauto * 0\n", "s");
  SimOptions options;
  options.max_firings = 10;
  Simulator sut(net, script.script, options);
  const SimSummary summary = sut.run();
  EXPECT_EQ(summary.firings, 10U);
  EXPECT_EQ(summary.stop_reason, "step limit");
}

TEST(Simulator, RandomRunsAreRepeatableForASeed) {
  auto net = test::compile_text(CYCLE);
  auto run_once = [&] {
    SimOptions options;
    options.random = true;
    options.seed = 42;
    options.max_firings = 200;
    Simulator sut(net, SimScript{}, options);
    Log log(*net);
    sut.add_observer(&log);
    sut.run();
    return log.lines;
  };
  const auto first = run_once();
  EXPECT_EQ(first.size(), 200U);
  EXPECT_EQ(first, run_once());
}

}  // namespace
}  // namespace cellnet::engine
