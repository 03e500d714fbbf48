// SPDX-License-Identifier: Apache-2.0
// Derived signals (issue 13 item 4, the paper's sensing functions): the `derived:` section read with
// FILE:LINE:COL errors, what an expression may read, binding into the compiled net, evaluation, and the
// analyser's view (free, or fixed by --gates).
#include <gtest/gtest.h>

#include "cellnet/net/derived_signal.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "cellnet/net/load.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

/// A net with one action place and the derived signals given (each line `NAME: EXPRESSION`, indented by 2).
std::string net_with(const std::string& derived) {
  return "net: d\n"
         "places:\n"
         "  - {id: idle, tokens: 1}\n"
         "  - id: grasp\n"
         "    action: {device: hand, command: GRASP}\n"
         "transitions:\n"
         "  - {id: pick, in: [idle], out: [grasp], permissive: [part_ready]}\n"
         "  - {id: grasped, in: [grasp], out: [idle]}\n"
         "derived:\n" +
         derived;
}

net::LoadResult load(const std::string& text) { return net::load_net_text(text, "d.yaml"); }

/// The first problem loading `text` reports, as FILE:LINE:COL: message.
std::string first_problem(const std::string& text) {
  const auto result = load(text);
  EXPECT_FALSE(result.ok());
  return result.diagnostics.ok() ? std::string{} : base::format(result.diagnostics.items().front());
}

std::shared_ptr<const net::CompiledNet> compiled(const std::string& text) {
  auto result = load(text);
  EXPECT_TRUE(result.ok()) << result.diagnostics.to_string();
  return net::compile(result.net.value_or(net::Net{}));
}

TEST(DerivedSignals, CompileTheirSignalsSamplesAndReaders) {
  const auto sut = compiled(net_with("  part_ready: \"vision.parts_present and not hand.slipping\"\n"
                                     "  grip_ok: \"hand.slip[1] > 2.5 and done:grasp\"\n"));
  ASSERT_EQ(sut->derived.size(), 2U);
  const auto& part_ready = sut->derived[0];
  EXPECT_EQ(sut->signals[part_ready.signal].name, "part_ready");
  EXPECT_TRUE(sut->is_derived(part_ready.signal));
  ASSERT_EQ(part_ready.signal_inputs.size(), 2U);
  EXPECT_EQ(sut->signals[part_ready.signal_inputs[0]].name, "vision.parts_present");
  EXPECT_FALSE(sut->is_derived(part_ready.signal_inputs[0]));
  ASSERT_EQ(sut->samples.size(), 1U);
  EXPECT_EQ(sut->samples[0].name, "hand.slip");
  EXPECT_EQ(sut->samples[0].index, 1U);
  EXPECT_EQ(sut->sample_readers[0], std::vector<std::uint32_t>{1});
  const auto done = static_cast<net::SignalId>(sut->find_signal("done:grasp"));
  EXPECT_EQ(sut->signal_readers[done], std::vector<std::uint32_t>{1});
  // The gate `part_ready` of `pick` is the derived signal itself.
  EXPECT_EQ(sut->permissive[0].front().index, part_ready.signal);
}

TEST(DerivedSignals, EvaluateSignalsAndSampleComparisons) {
  const auto sut = compiled(net_with("  part_ready: \"(a or b) and not c\"\n  grip_ok: \"hand.slip[1] > 2.5\"\n"));
  auto value = [&](std::size_t d, std::vector<std::uint8_t> signals, double force) {
    std::vector<std::uint8_t> all(sut->signals.size(), 0);
    for (std::size_t i = 0; i < signals.size(); ++i) {
      all[static_cast<std::size_t>(sut->find_signal(std::string(1, static_cast<char>('a' + i))))] = signals[i];
    }
    const std::vector<double> samples{force};
    return net::evaluate_derived(sut->derived[d].expression, all, samples);
  };
  EXPECT_TRUE(value(0, {1, 0, 0}, 0));
  EXPECT_TRUE(value(0, {0, 1, 0}, 0));
  EXPECT_FALSE(value(0, {1, 1, 1}, 0));
  EXPECT_FALSE(value(0, {0, 0, 0}, 0));
  EXPECT_FALSE(value(1, {}, 2.5));
  EXPECT_TRUE(value(1, {}, 2.51));
}

TEST(DerivedSignals, BadSyntaxIsRefusedAtItsLineAndColumn) {
  EXPECT_EQ(first_problem(net_with("  part_ready: \"vision.parts_present and and\"\n")),
            "d.yaml:10:41: expected a place id, a number, `(`, `not`, `enabled(T)`, `true` or `false`, found 'and'");
  EXPECT_NE(first_problem(net_with("  part_ready: [a, b]\n")).find("d.yaml:10:15: the expression of a derived signal"),
            std::string::npos);
  EXPECT_NE(first_problem("net: d\nderived: [a]\n").find("d.yaml:2:10: `derived` must be a mapping"),
            std::string::npos);
}

TEST(DerivedSignals, ACompareNameMustBeASampleValue) {
  EXPECT_EQ(first_problem(net_with("  part_ready: \"flag > 2\"\n")),
            "d.yaml:10:16: derived signal 'part_ready': 'flag' is in a comparison, so it must be a sample "
            "value DEVICE.SAMPLE or DEVICE.SAMPLE[K] (K from 0 to 63); a signal is read alone, or with `not`");
  EXPECT_NE(first_problem(net_with("  part_ready: \"hand.slip[64] > 2\"\n")).find("d.yaml:10:16:"), std::string::npos);
}

TEST(DerivedSignals, WhatAnExpressionMayNotReadIsRefused) {
  EXPECT_NE(first_problem(net_with("  part_ready: \"enabled(pick)\"\n")).find("enabled(...) asks about the marking"),
            std::string::npos);
  EXPECT_NE(first_problem(net_with("  part_ready: \"place:idle\"\n")).find("not places ('place:idle')"),
            std::string::npos);
  EXPECT_EQ(first_problem(net_with("  part_ready: \"done:grsp\"\n")),
            "d.yaml:10:16: derived signal 'part_ready': no action place 'grsp' for 'done:grsp' (did you mean "
            "'grasp'?)");
  EXPECT_NE(first_problem(net_with("  part_ready: \"not part_ready\"\n")).find("reads itself"), std::string::npos);
  EXPECT_NE(first_problem(net_with("  part_ready: \"later\"\n  later: \"a\"\n"))
                .find("reads derived signal 'later', declared after it"),
            std::string::npos);
  EXPECT_NE(first_problem(net_with("  done:x: \"a\"\n")).find("must be a signal name"), std::string::npos);
}

TEST(DerivedSignals, AnEarlierDerivedSignalMayBeRead) {
  const auto sut = compiled(net_with("  base: \"a and b\"\n  part_ready: \"base or c\"\n"));
  const auto base_signal = sut->derived[0].signal;
  EXPECT_EQ(sut->signal_readers[base_signal], std::vector<std::uint32_t>{1});
}

TEST(DerivedSignals, APropertyRefusesAFraction) {
  const auto result = load(
      "net: p\nplaces: [{id: a, tokens: 1}, b]\ntransitions: [{id: t, in: [a], out: [b]}]\nproperties:\n  - {name: half, never: \"a > 0.5\"}\n");
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.diagnostics.to_string().find("token counts are whole numbers"), std::string::npos);
}

TEST(DerivedSignals, FixedInputsFixTheDerivedSignalAndASampleLeavesItFree) {
  const auto sut = compiled(net_with("  part_ready: \"a and not b\"\n  grip_ok: \"hand.slip > 1 and a\"\n"));
  auto fixed = net::fix_derived(*sut, {{"a", true}, {"b", false}});
  EXPECT_EQ(fixed.at("part_ready"), true);
  EXPECT_EQ(fixed.count("grip_ok"), 0U);
  fixed = net::fix_derived(*sut, {{"a", true}});
  EXPECT_EQ(fixed.count("part_ready"), 0U);  // b is free, so part_ready is too
  fixed = net::fix_derived(*sut, {{"a", true}, {"b", true}, {"part_ready", true}});
  EXPECT_EQ(fixed.at("part_ready"), true);  // what --gates says of the derived signal itself wins
}

TEST(DerivedSignals, TheYamlWriterKeepsThem) {
  auto result = load(net_with("  part_ready: \"vision.parts_present and not hand.slipping\"\n"));
  ASSERT_TRUE(result.ok()) << result.diagnostics.to_string();
  const std::string text = net::to_yaml(*result.net, "out.yaml");
  const auto again = net::load_net_text(text, "out.yaml");
  ASSERT_TRUE(again.ok()) << again.diagnostics.to_string() << text;
  ASSERT_EQ(again.net->derived.size(), 1U);
  EXPECT_EQ(again.net->derived[0].expression, "vision.parts_present and not hand.slipping");
}

TEST(DerivedSignals, TheExampleNetIsAccepted) {
  const auto result = net::load_net(source_path("nets/sensing_pick.yaml"));
  EXPECT_TRUE(result.ok()) << result.diagnostics.to_string();
}

}  // namespace
}  // namespace cellnet::test
