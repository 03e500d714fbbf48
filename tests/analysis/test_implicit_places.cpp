// SPDX-License-Identifier: Apache-2.0
// Implicit places (issue 18 item 4): a place whose tokens are a non-negative combination of others' and that
// never holds back a firing is found from the invariants or a twin place, removed, and given back in every
// marking reported; a place that does hold a firing back, or that a property reads, stays. The reduced net
// has the original's states, edges and answers.
#include <gtest/gtest.h>

#include <string>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/implicit_places.hpp"
#include "cellnet/analysis/structural_reduction.hpp"
#include "cellnet/net/condition.hpp"
#include "net_text.hpp"
#include "reduction_tests.hpp"

namespace cellnet::test {
namespace {

using analysis::question::DEADLOCK;
using analysis::question::PROPERTIES;

/// Two workers idle -> busy -> idle, each start taking a token of `sem` and each stop giving it back; worker 1
/// may instead finish into `done` for good (worker 0 cycles for ever, so there is no dead marking).
std::string workers(int sem_tokens) {
  return "net: sem\nsemantics: pt\nplaces:\n  - {id: sem, tokens: " + std::to_string(sem_tokens) +
         "}\n  - {id: idle0, tokens: 1}\n  - busy0\n  - {id: idle1, tokens: 1}\n  - busy1\n  - done\n"
         "transitions:\n  - {id: start0, in: [idle0, sem], out: [busy0]}\n"
         "  - {id: stop0, in: [busy0], out: [idle0, sem]}\n"
         "  - {id: start1, in: [idle1, sem], out: [busy1]}\n"
         "  - {id: stop1, in: [busy1], out: [idle1, sem]}\n"
         "  - {id: finish1, in: [busy1], out: [done, sem]}\n";
}

std::vector<std::string> names(const std::vector<analysis::ImplicitPlace>& found) {
  std::vector<std::string> out;
  for (const auto& f : found) out.push_back(f.place);
  return out;
}

std::vector<bool> all(const net::CompiledNet& net) { return std::vector<bool>(net.place_count(), true); }

TEST(ImplicitPlaces, ASemaphoreWithATokenPerWorkerIsImplicitAndAMutexIsNot) {
  // sem + busy0 + busy1 = 2, idle0 + busy0 = 1 and idle1 + busy1 + done = 1: sem = idle0 + idle1 + done,
  // so a start finds sem marked whenever its idle place is.
  const auto counting = pt(workers(2));
  const auto found = analysis::find_implicit_places(*counting, all(*counting));
  ASSERT_EQ(names(found), std::vector<std::string>{"sem"});
  EXPECT_EQ(found[0].divisor, 1);
  EXPECT_EQ(found[0].constant, 0);
  EXPECT_EQ(found[0].terms, (std::vector<std::pair<std::string, std::int64_t>>{{"idle0", 1}, {"idle1", 1}, {"done", 1}}));
  // With one token sem = idle0 + idle1 + done - 1: a start may find its idle place marked and sem empty, so
  // sem stays. idle0 = sem + busy1 instead: whenever sem is free worker 0 is idle, so idle0 holds nothing back.
  const auto mutex = pt(workers(1));
  EXPECT_EQ(names(analysis::find_implicit_places(*mutex, all(*mutex))), std::vector<std::string>{"idle0"});
  // Nor may a place go that must stay.
  std::vector<bool> keep_sem = all(*counting);
  keep_sem[static_cast<std::size_t>(counting->find_place("sem"))] = false;
  EXPECT_TRUE(analysis::find_implicit_places(*counting, keep_sem).empty());
}

TEST(ImplicitPlaces, ATwinPlaceWithMoreTokensGoesAndItsOriginalStays) {
  // `copy` has `a`'s incidence row and one more token: copy = a + 1 >= what any firing takes from it.
  const auto net = pt("net: twin\nsemantics: pt\nplaces:\n  - {id: a, tokens: 1}\n  - {id: copy, tokens: 2}\n  - b\n"
                      "transitions:\n  - {id: go, in: [a, copy], out: [b]}\n  - {id: back, in: [b], out: [a, copy]}\n");
  const auto found = analysis::find_implicit_places(*net, all(*net));
  ASSERT_EQ(names(found), std::vector<std::string>{"copy"});
  EXPECT_EQ(found[0].constant, 1);
  EXPECT_EQ(found[0].terms, (std::vector<std::pair<std::string, std::int64_t>>{{"a", 1}}));
}

TEST(ImplicitPlaces, TheReducedNetHasTheOriginalsStatesEdgesAndAnswers) {
  const auto net = pt(workers(2));
  // A property over kept places: worker 1 can be done while worker 0 is busy.
  base::Diagnostics problems;
  auto condition = net::parse_condition("done >= 1 and busy0 >= 1", {}, problems);
  ASSERT_TRUE(condition.has_value());
  ASSERT_TRUE(net::bind_condition(*condition, *net, "both", problems)) << problems.to_string();
  for (const bool por : {false, true}) {
    auto options = asking(DEADLOCK | PROPERTIES, por, true);
    options.properties.push_back(net::Property{"both", net::PropertyKind::REACHABLE, *condition, {}});
    const auto reduced = analysis::analyze(*net, options);
    options.structural = false;
    const auto whole = analysis::analyze(*net, options);
    EXPECT_EQ(reduced.reductions.front(), "structural");
    ASSERT_TRUE(reduced.removed.has_value());
    EXPECT_EQ(reduced.removed->implicit_places.size(), 1U);
    if (!por) {
      EXPECT_EQ(reduced.states, whole.states);
      EXPECT_EQ(reduced.edges, whole.edges);
    }
    EXPECT_EQ(reduced.deadlock, whole.deadlock);
    ASSERT_EQ(reduced.properties.size(), 1U);
    EXPECT_EQ(reduced.properties[0].holds, true);
    EXPECT_EQ(reduced.properties[0].holds, whole.properties[0].holds);
    // The witness fires on the original net, and the marking shown has sem's tokens given back.
    ASSERT_TRUE(reduced.properties[0].witness.has_value());
    const auto end = replay(*net, reduced.properties[0].witness->witness);
    for (net::PlaceId p = 0; p < net->place_count(); ++p) {
      const auto& shown = reduced.properties[0].witness->marking;
      const auto it = shown.find(net->place_ids[p]);
      EXPECT_EQ(it == shown.end() ? 0U : it->second, end[p]) << net->place_ids[p];
    }
  }
}

TEST(ImplicitPlaces, APlaceAPropertyReadsIsKept) {
  const auto net = pt(workers(2));
  base::Diagnostics problems;
  auto condition = net::parse_condition("sem >= 2", {}, problems);
  ASSERT_TRUE(condition.has_value());
  ASSERT_TRUE(net::bind_condition(*condition, *net, "free", problems));
  auto options = asking(PROPERTIES, false, true);
  options.properties.push_back(net::Property{"free", net::PropertyKind::ALWAYS, *condition, {}});
  const auto r = analysis::analyze(*net, options);
  EXPECT_FALSE(r.removed.has_value());
  EXPECT_TRUE(r.reductions.empty());
  EXPECT_EQ(r.properties.at(0).holds, false);
}

TEST(ImplicitPlaces, TheDeadlockQuestionAlsoDropsThemAndShowsTheirTokens) {
  // One worker that finishes for good: sem = idle0 + done + 1 (one spare token) is implicit.
  const auto net = pt("net: one\nsemantics: pt\nplaces:\n  - {id: sem, tokens: 2}\n  - {id: idle0, tokens: 1}\n  - busy0\n"
                      "  - done\ntransitions:\n  - {id: start0, in: [idle0, sem], out: [busy0]}\n"
                      "  - {id: finish0, in: [busy0], out: [done, sem]}\n");
  const auto r = analysis::analyze(*net, asking(DEADLOCK, false, true));
  ASSERT_EQ(r.deadlock, true);
  ASSERT_TRUE(r.removed.has_value());
  EXPECT_EQ(names(r.removed->implicit_places), std::vector<std::string>{"sem"});
  ASSERT_FALSE(r.deadlocks.empty());
  EXPECT_EQ(r.deadlocks[0].marking.at("sem"), 2U);
  EXPECT_EQ(r.deadlocks[0].marking.at("done"), 1U);
  EXPECT_TRUE(pt_dead(*net, replay(*net, r.deadlocks[0].witness)));
}

}  // namespace
}  // namespace cellnet::test
