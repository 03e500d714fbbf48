// SPDX-License-Identifier: Apache-2.0
// Structural reduction (issue 18 item 4): dead transitions, post- and pre-agglomeration keep the deadlock answer and
// its dead markings, witnesses fire on the original net, and the reduction is off where it would not keep the
// answer. The MCC correctness models with a deadlock check every witness on the contest's own nets.
#include <gtest/gtest.h>

#include <string>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/structural_reduction.hpp"
#include "cellnet/net/load.hpp"
#include "mcc_suite.hpp"
#include "net_text.hpp"
#include "reduction_tests.hpp"

namespace cellnet::test {
namespace {

using analysis::question::DEADLOCK;
using analysis::question::SAFE;

/// Three workers idle -> busy -> done, each choosing at `busy` to finish or to fail into a place that only a
/// missing `repair` token would clear; `finish` needs all of them done.
const char* const WORKERS =
    "net: workers\nplaces:\n  - end\n  - repair\n"
    "  - {id: idle0, tokens: 1}\n  - busy0\n  - done0\n  - broken0\n"
    "  - {id: idle1, tokens: 1}\n  - busy1\n  - done1\n  - broken1\n"
    "  - {id: idle2, tokens: 1}\n  - busy2\n  - done2\n  - broken2\n"
    "transitions:\n  - {id: finish, in: [done0, done1, done2], out: [end]}\n"
    "  - {id: start0, in: [idle0], out: [busy0]}\n  - {id: stop0, in: [busy0], out: [done0]}\n"
    "  - {id: fail0, in: [busy0], out: [broken0]}\n  - {id: fix0, in: [broken0, repair], out: [idle0]}\n"
    "  - {id: start1, in: [idle1], out: [busy1]}\n  - {id: stop1, in: [busy1], out: [done1]}\n"
    "  - {id: fail1, in: [busy1], out: [broken1]}\n  - {id: fix1, in: [broken1, repair], out: [idle1]}\n"
    "  - {id: start2, in: [idle2], out: [busy2]}\n  - {id: stop2, in: [busy2], out: [done2]}\n"
    "  - {id: fail2, in: [busy2], out: [broken2]}\n  - {id: fix2, in: [broken2, repair], out: [idle2]}\n";

TEST(StructuralReduction, ASequenceIsAgglomeratedAndNeverMarkedPlacesKillTheirTransitions) {
  const auto net = pt(WORKERS);
  const auto sut = analysis::reduce_for_deadlocks(*net);
  ASSERT_TRUE(sut.has_value());
  // `repair` is never marked: the fixes are dead; then each busy place sits between its start and its two ends.
  EXPECT_EQ(sut->removed.dead_transitions, (std::vector<std::string>{"fix0", "fix1", "fix2"}));
  EXPECT_EQ(sut->removed.places, (std::vector<std::string>{"busy0", "busy1", "busy2"}));
  EXPECT_EQ(sut->removed.transitions_before, 13U);
  EXPECT_EQ(sut->removed.transitions_after, 7U);  // finish, and start.stop, start.fail per worker
  EXPECT_LT(sut->net->place_count(), net->place_count());
  EXPECT_EQ(sut->original_witness({"start0.fail0"}), (std::vector<std::string>{"start0", "fail0"}));
}

TEST(StructuralReduction, EveryDeadMarkingIsKeptAndItsWitnessFiresOnTheOriginal) {
  const auto net = pt(WORKERS);
  const auto whole = analysis::analyze(*net, asking(DEADLOCK, false, false));
  const auto sut = analysis::analyze(*net, asking(DEADLOCK, false, true));
  ASSERT_EQ(whole.deadlock, true);
  ASSERT_EQ(sut.deadlock, true);
  // Each worker ends done or broken: 2^3 dead markings (all done ends with `finish` fired), in both nets. The
  // safeness question keeps the search going past the first one.
  const auto counting = asking(DEADLOCK | SAFE, false, false);
  EXPECT_EQ(analysis::analyze(*net, counting).deadlock_count, 8U);
  EXPECT_EQ(analysis::analyze(*analysis::reduce_for_deadlocks(*net)->net, counting).deadlock_count, 8U);
  EXPECT_EQ(sut.reductions, std::vector<std::string>{"structural"});
  ASSERT_TRUE(sut.removed.has_value());
  EXPECT_FALSE(whole.removed.has_value());
  ASSERT_FALSE(sut.deadlocks.empty());
  for (const auto& d : sut.deadlocks) {
    const auto end = replay(*net, d.witness);
    EXPECT_TRUE(pt_dead(*net, end));
    for (const auto& [place, tokens] : d.marking) {
      EXPECT_EQ(end[static_cast<std::size_t>(net->find_place(place))], tokens) << place;
    }
  }
}

TEST(StructuralReduction, APlaceWithASecondProducerAndAReaderStays) {
  // `mid` has two producers and is read by `peek`; `flag` is read by `use`: no agglomeration holds, and
  // nothing is dead.
  const auto net = pt("net: kept\nplaces:\n  - {id: a, tokens: 1}\n  - {id: b, tokens: 1}\n  - mid\n  - out\n"
                      "  - {id: flag, tokens: 1}\n  - {id: x, tokens: 1}\n  - y\ntransitions:\n"
                      "  - {id: fromA, in: [a], out: [mid]}\n  - {id: fromB, in: [b], out: [mid]}\n"
                      "  - {id: use, in: [mid], read: [flag], out: [out]}\n"
                      "  - {id: peek, in: [x], read: [mid], out: [y]}\n");
  // Only `flag` goes: it always holds its one token (an implicit place, test_implicit_places.cpp).
  const auto sut = analysis::reduce_for_deadlocks(*net);
  ASSERT_TRUE(sut.has_value());
  EXPECT_TRUE(sut->removed.places.empty());
  EXPECT_TRUE(sut->removed.pre_agglomerated.empty());
  EXPECT_TRUE(sut->removed.dead_transitions.empty());
  ASSERT_EQ(sut->removed.implicit_places.size(), 1U);
  EXPECT_EQ(sut->removed.implicit_places[0].place, "flag");
}

/// The number of dead markings of `net` (every question asked keeps the search going to the end).
std::size_t dead_markings(const net::CompiledNet& net) {
  const auto report = analysis::analyze(net, asking(analysis::question::ALL, false, false));
  EXPECT_FALSE(report.partial);
  return report.deadlock_count;
}

/// Two producers `fromA`, `fromB` of `mid` and its one consumer `use`, with `extra` lines of places and
/// transitions added; the base net fuses `use` into each producer.
std::string two_producers(const std::string& mid, const std::string& use, const std::string& extra = "",
                          const std::string& from_a = "{id: fromA, in: [a], out: [mid]}") {
  return "net: pre\nsemantics: pt\nplaces:\n  - {id: a, tokens: 1}\n  - {id: b, tokens: 1}\n  - " + mid +
         "\n  - out\n  - {id: c, tokens: 1}\n  - sink\n  - {id: x, tokens: 1}\n  - y\ntransitions:\n  - " + from_a +
         "\n  - {id: fromB, in: [b], out: [mid]}\n  - " + use +
         "\n  - {id: drain, in: [c], out: [sink]}\n  - {id: again, in: [out, sink], out: [a]}\n" + extra;
}

TEST(StructuralReduction, PreAgglomerationFusesTheOneConsumerIntoEachProducer) {
  const auto net = pt(two_producers("mid", "{id: use, in: [mid], out: [out]}"));
  const auto sut = analysis::reduce_for_deadlocks(*net);
  ASSERT_TRUE(sut.has_value());
  EXPECT_EQ(sut->removed.pre_agglomerated, std::vector<std::string>{"mid"});
  EXPECT_TRUE(sut->removed.places.empty());
  EXPECT_EQ(sut->removed.transitions_before, 5U);
  EXPECT_EQ(sut->removed.transitions_after, 4U);  // fromA.use, fromB.use, drain, again
  EXPECT_GE(sut->net->find_transition("fromA.use"), 0);
  EXPECT_GE(sut->net->find_transition("fromB.use"), 0);
  EXPECT_LT(sut->net->find_place("mid"), 0);
  EXPECT_EQ(sut->original_witness({"fromB.use", "drain"}), (std::vector<std::string>{"fromB", "use", "drain"}));
  // The same dead markings: b's token used and c drained, or a's token through `again` and back.
  EXPECT_EQ(dead_markings(*sut->net), dead_markings(*net));
  EXPECT_GT(dead_markings(*net), 0U);
  const auto report = analysis::analyze(*net, asking(DEADLOCK, false, true));
  ASSERT_EQ(report.deadlock, true);
  ASSERT_TRUE(report.removed.has_value());
  EXPECT_EQ(report.removed->pre_agglomerated, std::vector<std::string>{"mid"});
  for (const auto& d : report.deadlocks) EXPECT_TRUE(pt_dead(*net, replay(*net, d.witness)));
}

TEST(StructuralReduction, PreAgglomerationLeavesAPlaceWhereItsRuleDoesNotHold) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"mid initially marked", two_producers("{id: mid, tokens: 1}", "{id: use, in: [mid], out: [out]}")},
      {"use has a second input", two_producers("mid", "{id: use, in: [mid, c], out: [out]}")},
      {"use reads a second place", two_producers("mid", "{id: use, in: [mid], read: [c], out: [out]}")},
      {"mid is read", two_producers("mid", "{id: use, in: [mid], out: [out]}",
                                    "  - {id: peek, in: [x], read: [mid], out: [y]}\n")},
      {"use takes two tokens", two_producers("mid", "{id: use, in: [{place: mid, weight: 2}], out: [out]}")},
      {"a producer puts two tokens", two_producers("mid", "{id: use, in: [mid], out: [out]}", "",
                                                   "{id: fromA, in: [a], out: [{place: mid, weight: 2}]}")},
      {"a producer takes from mid", two_producers("mid", "{id: use, in: [mid], out: [out]}", "",
                                                  "{id: fromA, in: [a, mid], out: [{place: mid, weight: 2}]}")},
  };
  for (const auto& [why, text] : cases) {
    SCOPED_TRACE(why);
    const auto net = pt(text);
    const auto sut = analysis::reduce_for_deadlocks(*net);
    if (!sut) continue;  // nothing at all removed
    EXPECT_TRUE(sut->removed.pre_agglomerated.empty());
    EXPECT_TRUE(sut->removed.places.empty());
    EXPECT_EQ(dead_markings(*sut->net), dead_markings(*net));
  }
}

TEST(StructuralReduction, TheTwoAgglomerationsChain) {
  // mid1 has one producer `go` and two consumers: post-agglomerated into go.step and go.alt. Then mid2 has two
  // producers, go.step and `other`, and one consumer `last`: pre-agglomerated into go.step.last and other.last.
  const auto net = pt("net: chain\nplaces:\n  - {id: a, tokens: 1}\n  - {id: b, tokens: 1}\n  - mid1\n  - mid2\n"
                      "  - done\n  - side\ntransitions:\n  - {id: go, in: [a], out: [mid1]}\n"
                      "  - {id: step, in: [mid1], out: [mid2]}\n  - {id: alt, in: [mid1], out: [side]}\n"
                      "  - {id: other, in: [b], out: [mid2]}\n  - {id: last, in: [mid2], out: [done]}\n");
  const auto sut = analysis::reduce_for_deadlocks(*net);
  ASSERT_TRUE(sut.has_value());
  EXPECT_EQ(sut->removed.places, std::vector<std::string>{"mid1"});
  EXPECT_EQ(sut->removed.pre_agglomerated, std::vector<std::string>{"mid2"});
  EXPECT_EQ(sut->removed.transitions_after, 3U);  // go.alt, go.step.last, other.last
  EXPECT_EQ(sut->original_witness({"go.step.last"}), (std::vector<std::string>{"go", "step", "last"}));
  EXPECT_EQ(dead_markings(*sut->net), dead_markings(*net));
  const auto report = analysis::analyze(*net, asking(DEADLOCK, false, true));
  ASSERT_EQ(report.deadlock, true);
  for (const auto& d : report.deadlocks) EXPECT_TRUE(pt_dead(*net, replay(*net, d.witness)));
}

TEST(StructuralReduction, IsOffWhenMoreThanTheDeadlockQuestionIsAsked) {
  const auto net = pt(WORKERS);
  const auto sut = analysis::analyze(*net, asking(DEADLOCK | SAFE, false, true));
  EXPECT_FALSE(sut.removed.has_value());
  EXPECT_TRUE(sut.reductions.empty());
  EXPECT_FALSE(analysis::structural_reduction_applies(*net::compile(net_from_text(WORKERS), net::Semantics::CE)));
  const auto gated = pt("net: gated\nplaces:\n  - {id: a, tokens: 1}\n  - b\n  - c\ntransitions:\n"
                        "  - {id: go, in: [a], out: [b]}\n  - {id: on, in: [b], out: [c], permissive: [start]}\n");
  EXPECT_FALSE(analysis::structural_reduction_applies(*gated));
}

TEST(StructuralReduction, TheDeadMarkingsOfTheMccModelsAreDeadOnTheOriginalNet) {
  std::size_t checked = 0;
  for (auto& row : mcc_table("answers.tsv")) {
    if (row["tier"] != "correctness" || row["deadlock"] != "T") continue;
    auto loaded = net::load_net(mcc_dir() + "/models/" + row["model"] + ".pnml");
    ASSERT_TRUE(loaded.ok()) << row["model"];
    const auto net = net::compile(*loaded.net, net::Semantics::PT);
    for (const bool por : {false, true}) {
      auto options = asking(DEADLOCK, false, true);
      options.partial_order = por;
      const auto sut = analysis::analyze(*net, options);
      ASSERT_EQ(sut.deadlock, true) << row["model"];
      ASSERT_FALSE(sut.deadlocks.empty()) << row["model"];
      const auto end = replay(*net, sut.deadlocks.front().witness);
      EXPECT_TRUE(pt_dead(*net, end)) << row["model"] << (por ? " with stubborn sets" : "");
      // The marking shown is the original's: the removed places' tokens given back, agglomerated places empty.
      for (net::PlaceId p = 0; p < net->place_count(); ++p) {
        const auto shown = sut.deadlocks.front().marking.find(net->place_ids[p]);
        const std::uint32_t tokens = shown == sut.deadlocks.front().marking.end() ? 0U : shown->second;
        EXPECT_EQ(tokens, end[p]) << row["model"] << " " << net->place_ids[p];
      }
    }
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "MCC suite not found at " << mcc_dir();
}

}  // namespace
}  // namespace cellnet::test
