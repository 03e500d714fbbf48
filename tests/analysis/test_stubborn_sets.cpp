// SPDX-License-Identifier: Apache-2.0
// Stubborn-set reduction (issue 18 item 3): the reduced search keeps every dead marking and every reachable goal,
// stores fewer states where transitions are independent, gives witnesses that fire on the full net, and is off
// where it would not keep the answer.
#include <gtest/gtest.h>

#include <string>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/stubborn_set.hpp"
#include "net_text.hpp"
#include "reduction_tests.hpp"
#include "switches_net.hpp"

namespace cellnet::test {
namespace {

using analysis::question::DEADLOCK;
using analysis::question::PROPERTIES;
using analysis::question::SAFE;

/// `n` independent workers that each go idle -> busy -> done, and a `finish` that needs them all done: 3^n
/// markings in all, a dead one at the end; with `cycle`, each done worker may go back to idle (no deadlock).
std::string workers(int n, bool cycle) {
  std::string places = "places:\n  - end\n";
  std::string transitions = "transitions:\n  - {id: finish, in: [";
  std::string body;
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i);
    places += "  - {id: idle" + k + ", tokens: 1}\n  - busy" + k + "\n  - done" + k + "\n";
    transitions += (i == 0 ? "" : ", ") + std::string("done") + k;
    body += "  - {id: start" + k + ", in: [idle" + k + "], out: [busy" + k + "]}\n";
    body += "  - {id: stop" + k + ", in: [busy" + k + "], out: [done" + k + "]}\n";
    if (cycle) body += "  - {id: again" + k + ", in: [done" + k + "], out: [idle" + k + "]}\n";
  }
  transitions += "], out: [end]}\n";
  return "net: workers\n" + places + transitions + body;
}

std::shared_ptr<const net::CompiledNet> pt(const std::string& yaml) {
  return net::compile(net_from_text(yaml), net::Semantics::PT);
}

/// One property `name` of `kind` over `condition`, bound to `net`.
net::Property property(const std::string& condition, net::PropertyKind kind, const net::CompiledNet& net) {
  base::Diagnostics d;
  auto c = net::parse_condition(condition, base::SourceLocation{"t", 1, 1}, d);
  EXPECT_TRUE(c && net::bind_condition(*c, net, "p", d)) << d.to_string();
  return net::Property{"p", kind, c.value_or(net::Condition{}), {}};
}

TEST(StubbornSets, DeadlockOfIndependentWorkersIsFoundInFewerStates) {
  const auto net = pt(workers(8, false));
  const auto full = analysis::analyze(*net, asking(DEADLOCK, false, false));
  const auto sut = analysis::analyze(*net, asking(DEADLOCK, true, false));
  ASSERT_EQ(full.deadlock, true);
  ASSERT_EQ(sut.deadlock, true);
  EXPECT_EQ(sut.reductions, std::vector<std::string>{"stubborn-sets"});
  EXPECT_TRUE(full.reductions.empty());
  EXPECT_LT(sut.states * 10, full.states) << sut.states << " against " << full.states;
  ASSERT_FALSE(sut.deadlocks.empty());
  const auto end = replay(*net, sut.deadlocks.front().witness);
  EXPECT_EQ(end[static_cast<std::size_t>(net->find_place("end"))], 1U);
}

TEST(StubbornSets, EveryDeadMarkingIsKept) {
  // Six workers that each end left or right: 3^6 markings, 2^6 of them dead.
  std::string yaml = "net: choices\nplaces:\n";
  std::string transitions = "transitions:\n";
  for (int i = 0; i < 6; ++i) {
    const std::string k = std::to_string(i);
    yaml += "  - {id: idle" + k + ", tokens: 1}\n  - left" + k + "\n  - right" + k + "\n";
    transitions += "  - {id: l" + k + ", in: [idle" + k + "], out: [left" + k + "]}\n";
    transitions += "  - {id: r" + k + ", in: [idle" + k + "], out: [right" + k + "]}\n";
  }
  const auto net = pt(yaml + transitions);
  // An unreachable `reachable` property keeps the search going to the end, so every dead marking is counted.
  auto reduced = asking(DEADLOCK | PROPERTIES, true, false);
  reduced.properties.push_back(property("left0 and right0", net::PropertyKind::REACHABLE, *net));
  auto full = reduced;
  full.partial_order = false;
  const auto sut = analysis::analyze(*net, reduced);
  const auto whole = analysis::analyze(*net, full);
  EXPECT_FALSE(sut.partial);
  EXPECT_EQ(whole.states, 729U);
  EXPECT_EQ(whole.deadlock_count, 64U);
  EXPECT_EQ(sut.deadlock_count, 64U);
  EXPECT_EQ(sut.properties.at(0).holds, false);
  EXPECT_LT(sut.states, whole.states);
  EXPECT_EQ(sut.reductions.size(), 1U);
}

TEST(StubbornSets, ACycleOfWorkersIsDeadlockFreeInTheReducedSpaceToo) {
  const auto net = pt("net: ring\nplaces:\n  - {id: a0, tokens: 1}\n  - b0\n  - {id: a1, tokens: 1}\n  - b1\n"
                      "  - {id: a2, tokens: 1}\n  - b2\ntransitions:\n"
                      "  - {id: go0, in: [a0], out: [b0]}\n  - {id: back0, in: [b0], out: [a0]}\n"
                      "  - {id: go1, in: [a1], out: [b1]}\n  - {id: back1, in: [b1], out: [a1]}\n"
                      "  - {id: go2, in: [a2], out: [b2]}\n  - {id: back2, in: [b2], out: [a2]}\n");
  const auto sut = analysis::analyze(*net, asking(DEADLOCK, true, false));
  EXPECT_EQ(sut.deadlock, false);
  EXPECT_FALSE(sut.partial);
  EXPECT_LT(sut.states, 8U);
}

TEST(StubbornSets, AReachableGoalIsReachedWithAWitnessOfTheFullNet) {
  const auto net = pt(workers(8, false));
  auto options = asking(PROPERTIES, true, false);
  options.properties.push_back(property("done3 and done5 and idle0", net::PropertyKind::REACHABLE, *net));
  const auto sut = analysis::analyze(*net, options);
  ASSERT_EQ(sut.properties.size(), 1U);
  ASSERT_EQ(sut.properties[0].holds, true);
  ASSERT_TRUE(sut.properties[0].witness);
  const auto m = replay(*net, sut.properties[0].witness->witness);
  EXPECT_EQ(m[static_cast<std::size_t>(net->find_place("done3"))], 1U);
  EXPECT_EQ(m[static_cast<std::size_t>(net->find_place("done5"))], 1U);
  EXPECT_EQ(m[static_cast<std::size_t>(net->find_place("idle0"))], 1U);
}

TEST(StubbornSets, AnAlwaysAndAnUnreachableGoalAreDecidedLikeTheFullSearch) {
  const auto net = pt(workers(6, false));
  for (const auto& [text, kind] : std::vector<std::pair<std::string, net::PropertyKind>>{
           {"idle0 + busy0 + done0 == 1", net::PropertyKind::ALWAYS},
           {"end and idle2", net::PropertyKind::REACHABLE},
           {"enabled(finish) and busy1", net::PropertyKind::REACHABLE},
           {"not enabled(start4) or idle4", net::PropertyKind::ALWAYS},
           {"done0 + done1 != 2 or busy2", net::PropertyKind::ALWAYS},
           {"busy0 + busy1 + busy2 >= 3", net::PropertyKind::NEVER}}) {
    auto reduced = asking(PROPERTIES, true, false);
    reduced.properties.push_back(property(text, kind, *net));
    auto full = asking(PROPERTIES, false, false);
    full.properties.push_back(property(text, kind, *net));
    const auto r = analysis::analyze(*net, reduced);
    const auto f = analysis::analyze(*net, full);
    ASSERT_TRUE(f.properties[0].holds.has_value()) << text;
    EXPECT_EQ(r.properties[0].holds, f.properties[0].holds) << text;
    EXPECT_EQ(r.reductions.size(), 1U) << text;
  }
}

TEST(StubbornSets, QuestionsThatNeedEveryMarkingTurnTheReductionOff) {
  const auto net = pt(workers(3, false));
  EXPECT_TRUE(analysis::analyze(*net, asking(DEADLOCK | SAFE, true, false)).reductions.empty());
  auto bounded = asking(PROPERTIES, true, false);
  bounded.bounds.push_back(analysis::Bound{"b", net::TokenSum{}});
  EXPECT_TRUE(analysis::analyze(*net, bounded).reductions.empty());
  // Under ce a full output place blocks a firing: the rules do not cover it.
  EXPECT_FALSE(analysis::StubbornSets::applies_to(*net::compile(net_from_text(workers(3, false)), net::Semantics::CE)));
}

TEST(StubbornSets, AnEnabledMemberBringsTheTransitionsItConflictsWith) {
  const std::string choice = "net: choice\nplaces:\n  - {id: p, tokens: 1}\n  - {id: q, tokens: 1}\n  - a\n  - b\n"
                             "  - c\ntransitions:\n  - {id: left, in: [p], out: [a]}\n"
                             "  - {id: right, in: [p], out: [b]}\n";
  const auto net = pt(choice);
  analysis::StubbornSets sut(*net);
  std::vector<char> fire;
  sut.choose(net->initial.data(), std::vector<net::TransitionId>{0, 1}, {}, true, fire);
  EXPECT_EQ(fire, (std::vector<char>{1, 1}));  // left and right take the same token: neither goes alone

  // With an independent `other` enabled too, the smallest set of the seeds tried is the one chosen.
  const auto wider = pt(choice + "  - {id: other, in: [q], out: [c]}\n");
  analysis::StubbornSets three(*wider);
  three.choose(wider->initial.data(), std::vector<net::TransitionId>{0, 1, 2}, {}, true, fire);
  EXPECT_EQ(fire, (std::vector<char>{0, 0, 1}));
}

}  // namespace
}  // namespace cellnet::test
