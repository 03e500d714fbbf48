// SPDX-License-Identifier: Apache-2.0
// The structural proof of deadlock freedom (deadlock_proof.hpp) and its clause search: it proves Dijkstra's
// token ring (the contest's TokenRing family) free of dead markings without a search, never claims it of a net
// that has one, and `analyze` answers with it where it holds.
#include <gtest/gtest.h>

#include <string>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/deadlock_proof.hpp"
#include "clause_search.hpp"
#include "reduction_tests.hpp"
#include "two_robot_deadlock.hpp"

namespace cellnet::test {
namespace {

using analysis::question::DEADLOCK;
using analysis::detail::negative;
using analysis::detail::positive;
using analysis::detail::Satisfiable;

/// Dijkstra's K-state ring of n processes, as the contest's TokenRing: place s_i_v is process i holding value
/// v; process 0 moves on (v to v+1 mod k) when its predecessor holds its value, any other process copies its
/// predecessor's value when it differs. `skip_main` leaves out process 0's move from that value (-1: none).
std::string ring(int n, int k, int skip_main = -1) {
  const auto s = [](int i, int v) { return "s_" + std::to_string(i) + "_" + std::to_string(v); };
  std::string text = "net: ring\nsemantics: pt\nplaces:\n";
  for (int i = 0; i < n; ++i) {
    for (int v = 0; v < k; ++v) text += "  - {id: " + s(i, v) + (v == i % k ? ", tokens: 1}\n" : "}\n");
  }
  text += "transitions:\n";
  for (int v = 0; v < k; ++v) {
    if (v == skip_main) continue;
    text += "  - {id: main_" + std::to_string(v) + ", in: [" + s(0, v) + "], read: [" + s(n - 1, v) + "], out: [" +
            s(0, (v + 1) % k) + "]}\n";
  }
  for (int i = 1; i < n; ++i) {
    for (int x = 0; x < k; ++x) {
      for (int y = 0; y < k; ++y) {
        if (x == y) continue;
        text += "  - {id: copy_" + std::to_string(i) + "_" + std::to_string(x) + "_" + std::to_string(y) +
                ", in: [" + s(i, x) + "], read: [" + s(i - 1, y) + "], out: [" + s(i, y) + "]}\n";
      }
    }
  }
  return text;
}

TEST(DeadlockProof, TheTokenRingHasNoDeadMarkingAndTheSearchAgrees) {
  const auto net = pt(ring(4, 4));
  ASSERT_TRUE(analysis::deadlock_proof_applies(*net));
  EXPECT_TRUE(analysis::proves_deadlock_free(*net));
  EXPECT_EQ(analysis::analyze(*net, asking(DEADLOCK, false, false)).deadlock, false);
}

TEST(DeadlockProof, ARingThatCanStopIsNotClaimed) {
  // Without main_0, all processes holding 0 is dead (and reachable: process 0 reaches 0 again, the rest copy).
  const auto net = pt(ring(3, 3, 0));
  EXPECT_FALSE(analysis::proves_deadlock_free(*net));
  const auto searched = analysis::analyze(*net, asking(DEADLOCK, false, false));
  EXPECT_EQ(searched.deadlock, true);
  const auto answered = analysis::analyze(*net, asking(DEADLOCK, true, true));
  EXPECT_EQ(answered.deadlock, true);
  ASSERT_FALSE(answered.deadlocks.empty());
  EXPECT_TRUE(pt_dead(*net, replay(*net, answered.deadlocks.front().witness)));
  EXPECT_FALSE(analysis::proves_deadlock_free(*pt(TWO_ROBOT_DEADLOCK)));
}

TEST(DeadlockProof, AnalyzeAnswersByItWithoutASearchAndOnlyForTheDeadlockQuestion) {
  const auto net = pt(ring(3, 4));
  const auto sut = analysis::analyze(*net, asking(DEADLOCK, true, true));
  EXPECT_EQ(sut.deadlock, false);
  EXPECT_EQ(sut.reductions, std::vector<std::string>{"deadlock-proof"});
  EXPECT_EQ(sut.states, 0U);
  EXPECT_FALSE(sut.partial);
  // --reduce off, or a second question, searches.
  const auto off = analysis::analyze(*net, asking(DEADLOCK, true, false));
  EXPECT_EQ(off.deadlock, false);
  EXPECT_GT(off.states, 0U);
  const auto more = analysis::analyze(*net, asking(DEADLOCK | analysis::question::SAFE, true, true));
  EXPECT_GT(more.states, 0U);
}

TEST(DeadlockProof, TheInvariantsProveTwoRobotsThatTakeTheResourcesInTheSameOrder) {
  // Fig. 9 with both robots taking A first: no dead marking. No place set is conserved here (taking A joins
  // a robot's and A's places and drops a token), so the p-invariants (robot: idle + hasA + hasAB = 1; A: A +
  // both robots' hasA and hasAB = 1; B) make the proof.
  const auto net = pt("net: same_order\nsemantics: pt\nplaces:\n  - {id: r1_idle, tokens: 1}\n"
                      "  - {id: r2_idle, tokens: 1}\n  - {id: A, tokens: 1}\n  - {id: B, tokens: 1}\n"
                      "  - r1_hasA\n  - r1_hasAB\n  - r2_hasA\n  - r2_hasAB\ntransitions:\n"
                      "  - {id: r1_takeA, in: [r1_idle, A], out: [r1_hasA]}\n"
                      "  - {id: r1_takeB, in: [r1_hasA, B], out: [r1_hasAB]}\n"
                      "  - {id: r1_release, in: [r1_hasAB], out: [r1_idle, A, B]}\n"
                      "  - {id: r2_takeA, in: [r2_idle, A], out: [r2_hasA]}\n"
                      "  - {id: r2_takeB, in: [r2_hasA, B], out: [r2_hasAB]}\n"
                      "  - {id: r2_release, in: [r2_hasAB], out: [r2_idle, A, B]}\n");
  EXPECT_TRUE(analysis::proves_deadlock_free(*net));
  EXPECT_EQ(analysis::analyze(*net, asking(DEADLOCK, false, false)).deadlock, false);
}

TEST(DeadlockProof, AWeightedInputOrAGateTurnsItOff) {
  const auto weighted = pt("net: w\nsemantics: pt\nplaces:\n  - {id: a, tokens: 2}\ntransitions:\n"
                           "  - {id: t, in: [{place: a, weight: 2}], out: [{place: a, weight: 2}]}\n");
  EXPECT_FALSE(analysis::deadlock_proof_applies(*weighted));
  const auto gated = pt("net: g\nplaces:\n  - {id: a, tokens: 1}\n  - b\ntransitions:\n"
                        "  - {id: t, in: [a], out: [b], permissive: [start]}\n  - {id: u, in: [b], out: [a]}\n");
  EXPECT_FALSE(analysis::deadlock_proof_applies(*gated));
}

TEST(ClauseSearch, FindsAnAssignmentRefutesAContradictionAndStopsAtItsBound) {
  // (a or b) and (not a or b) and (a or not b): a = b = true.
  EXPECT_EQ(analysis::detail::satisfiable(2, {{positive(0), positive(1)}, {negative(0), positive(1)},
                                              {positive(0), negative(1)}}, 100),
            Satisfiable::YES);
  EXPECT_EQ(analysis::detail::satisfiable(2, {{positive(0), positive(1)}, {negative(0), positive(1)},
                                              {positive(0), negative(1)}, {negative(0), negative(1)}}, 100),
            Satisfiable::NO);
  EXPECT_EQ(analysis::detail::satisfiable(1, {{}}, 100), Satisfiable::NO);
  // Four pigeons in three holes: variable 3p + h is pigeon p in hole h. No assignment; the proof needs
  // more than two decisions.
  std::vector<std::vector<analysis::detail::Literal>> pigeons;
  for (std::uint32_t p = 0; p < 4; ++p) pigeons.push_back({positive(3 * p), positive(3 * p + 1), positive(3 * p + 2)});
  for (std::uint32_t h = 0; h < 3; ++h) {
    for (std::uint32_t p = 0; p < 4; ++p) {
      for (std::uint32_t q = p + 1; q < 4; ++q) pigeons.push_back({negative(3 * p + h), negative(3 * q + h)});
    }
  }
  EXPECT_EQ(analysis::detail::satisfiable(12, pigeons, 100'000), Satisfiable::NO);
  EXPECT_EQ(analysis::detail::satisfiable(12, pigeons, 2), Satisfiable::UNKNOWN);
}

}  // namespace
}  // namespace cellnet::test
