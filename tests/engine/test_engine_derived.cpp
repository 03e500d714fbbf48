// SPDX-License-Identifier: Apache-2.0
// Derived signals in the engine (issue 13 item 4): evaluated when an input changes, read by gates like any
// signal, traced as signal changes, carried over a reload; and the simulator's `sample` line.
#include <gtest/gtest.h>

#include "cellnet/base/overloaded.hpp"
#include "cellnet/engine/engine.hpp"
#include "cellnet/engine/sim_script.hpp"
#include "cellnet/engine/simulator.hpp"
#include "cellnet/net/load.hpp"
#include "engine_events.hpp"
#include "net_text.hpp"
#include "test_paths.hpp"

namespace cellnet::engine {
namespace {

using test::compile_text;

const char* const PICK = R"(
places: [{id: idle, tokens: 1}, picked, {id: held, tokens: 1}, lifted]
transitions:
  - {id: pick, in: [idle], out: [picked], permissive: [part_ready]}
  - {id: lift, in: [held], out: [lifted], permissive: [grip_ok]}
derived:
  part_ready: "vision.parts_present and not hand.slipping"
  grip_ok: "hand.slip[1] > 2.5"
)";

net::SignalId signal(const Engine& e, const std::string& id) {
  return static_cast<net::SignalId>(e.net().find_signal(id));
}

/// The signal changes in the outbox, as NAME=0|1, drained.
std::vector<std::string> signal_changes(Engine& e) {
  std::vector<std::string> out;
  e.drain(base::Overloaded{
      [&](const SignalEvent& s) { out.push_back(e.net().signals[s.signal].name + "=" + (s.value ? "1" : "0")); },
      [](const auto&) {}});
  return out;
}

TEST(DerivedSignalEngine, AGateOnADerivedSignalWaitsForItsExpression) {
  Engine sut(compile_text(PICK));
  test::EngineEvents events(sut);
  sut.run();
  EXPECT_TRUE(events.fired().empty());
  sut.set_signal(signal(sut, "hand.slipping"), true);
  sut.set_signal(signal(sut, "vision.parts_present"), true);
  sut.run();
  EXPECT_TRUE(events.fired().empty()) << "the hand slips";
  sut.set_signal(signal(sut, "hand.slipping"), false);
  sut.run();
  EXPECT_EQ(events.fired(), std::vector<std::string>{"pick"});
}

TEST(DerivedSignalEngine, ASampleAboveTheThresholdOpensTheGate) {
  Engine sut(compile_text(PICK));
  test::EngineEvents events(sut);
  const std::uint32_t force = sut.net().sample_index.at("hand.slip").front();
  EXPECT_TRUE(sut.set_sample(force, 2.5));
  sut.run();
  EXPECT_TRUE(events.fired().empty());
  EXPECT_FALSE(sut.set_sample(force, 2.5)) << "no change, nothing evaluated";
  sut.set_sample(force, 3.0);
  sut.run();
  EXPECT_EQ(events.fired(), std::vector<std::string>{"lift"});
}

TEST(DerivedSignalEngine, ChangesAreTracedAsSignalChangesOnlyWhenTheValueChanges) {
  Engine sut(compile_text(PICK));
  EXPECT_TRUE(signal_changes(sut).empty()) << "both derived signals start false";
  sut.set_signal(signal(sut, "vision.parts_present"), true);
  EXPECT_EQ(signal_changes(sut), (std::vector<std::string>{"vision.parts_present=1", "part_ready=1"}));
  sut.set_signal(signal(sut, "hand.slipping"), true);
  EXPECT_EQ(signal_changes(sut), (std::vector<std::string>{"hand.slipping=1", "part_ready=0"}));
  const std::uint32_t force = sut.net().sample_index.at("hand.slip").front();
  sut.set_sample(force, 1.0);
  EXPECT_TRUE(signal_changes(sut).empty());
  sut.set_sample(force, 4.0);
  EXPECT_EQ(signal_changes(sut), std::vector<std::string>{"grip_ok=1"});
}

TEST(DerivedSignalEngine, ANegatedExpressionHoldsFromTheStart) {
  Engine sut(compile_text(R"(
places: [{id: idle, tokens: 1}, done]
transitions: [{id: go, in: [idle], out: [done], permissive: [calm]}]
derived: {calm: "not alarm.any"}
)"));
  EXPECT_TRUE(sut.signal(signal(sut, "calm")));
  EXPECT_EQ(sut.run(), 1U);
}

TEST(DerivedSignalEngine, OnlyItsInputsSetADerivedSignalAndAForceOverridesIt) {
  Engine sut(compile_text(PICK));
  const auto part_ready = signal(sut, "part_ready");
  EXPECT_FALSE(sut.set_signal(part_ready, true));
  EXPECT_FALSE(sut.signal(part_ready));
  sut.force(part_ready, true);
  EXPECT_TRUE(sut.signal(part_ready));
  sut.set_signal(signal(sut, "vision.parts_present"), true);  // the expression is true now: held for release
  sut.set_signal(signal(sut, "vision.parts_present"), false);
  EXPECT_TRUE(sut.signal(part_ready)) << "forced";
  sut.release(part_ready);
  EXPECT_FALSE(sut.signal(part_ready)) << "the expression's last value";
}

TEST(DerivedSignalEngine, AReloadKeepsTheSamplesAndEvaluatesTheNewExpressions) {
  Engine old(compile_text(PICK));
  old.set_sample(old.net().sample_index.at("hand.slip").front(), 2.0);
  old.clear_outbox();
  std::string text = PICK;
  text.replace(text.find("> 2.5"), 5, "> 1.5");
  Engine sut(compile_text(text), old);
  EXPECT_EQ(sut.sample(sut.net().sample_index.at("hand.slip").front()), 2.0);
  EXPECT_TRUE(sut.signal(signal(sut, "grip_ok"))) << "2.0 N is enough for the new net";
}

/// The transitions a simulation fires, by id.
class Fired final : public SimObserver {
 public:
  explicit Fired(const net::CompiledNet& net) : net_(net) {}
  void on_fire(const FiringEvent& e) override { names.push_back(net_.transition_ids[e.transition]); }
  std::vector<std::string> names;

 private:
  const net::CompiledNet& net_;
};

TEST(DerivedSignalEngine, TheSimulatorPlaysSampleLinesOfTheExampleNet) {
  auto loaded = net::load_net(test::source_path("nets/sensing_pick.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  const auto net = net::compile(*loaded.net);
  auto script = read_sim_script(test::source_path("nets/sensing_pick.signals"));
  ASSERT_TRUE(script.diagnostics.ok()) << script.diagnostics.to_string();
  ASSERT_TRUE(check_sim_script(script.script, *net).ok());
  SimOptions options;
  options.max_firings = 6;
  Simulator sut(net, script.script, options);
  Fired fired(*net);
  sut.add_observer(&fired);
  sut.run();
  // The first grip (2.0 N, before 1.2 s) is too weak: the part is let go and picked again, then lifted.
  EXPECT_EQ(fired.names, (std::vector<std::string>{"pick", "weak_grip", "retry", "pick", "grasped", "lifted"}));
}

TEST(DerivedSignalEngine, ABadSampleLineIsRefusedAtItsColumn) {
  auto bad = parse_sim_script("at 1 sample hand.slip 0 x\n", "s.signals");
  ASSERT_FALSE(bad.diagnostics.ok());
  EXPECT_EQ(base::format(bad.diagnostics.items().front()), "s.signals:1:25: 'x' is not a number");
  bad = parse_sim_script("at 1 sample slip 1\n", "s.signals");
  EXPECT_EQ(base::format(bad.diagnostics.items().front()),
            "s.signals:1:13: 'slip' is not a sample name (DEVICE.SAMPLE)");
  auto unknown = parse_sim_script("at 1 sample vision.parts 3\nat 1 set part_ready\n", "s.signals");
  ASSERT_TRUE(unknown.diagnostics.ok());
  const auto checked = check_sim_script(unknown.script, *compile_text(PICK));
  EXPECT_NE(checked.to_string().find("s.signals:1:13: no derived signal of the net compares sample 'vision.parts'"),
            std::string::npos)
      << checked.to_string();
  EXPECT_NE(checked.to_string().find("s.signals:2:10: 'part_ready' is a derived signal"), std::string::npos);
}

}  // namespace
}  // namespace cellnet::engine
