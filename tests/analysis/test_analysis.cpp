// SPDX-License-Identifier: Apache-2.0
// Analysis (issue 3) on small nets whose answers are derived by hand and cross-checked by a brute-force
// enumeration written straight from DESIGN.md's firing rule, independent of the compiled net and the explorer.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/analysis/report.hpp"
#include "cellnet/net/io/yaml_reader.hpp"
#include "cellnet/net/validate.hpp"
#include "baseline_search.hpp"
#include "two_robot_deadlock.hpp"

namespace cellnet::analysis {
namespace {

net::Net net_from(const std::string& yaml) {
  auto r = net::parse_net_yaml(yaml, "test.yaml");
  EXPECT_TRUE(r.ok()) << r.diagnostics.to_string();
  EXPECT_TRUE(validate(*r.net).ok()) << validate(*r.net).to_string();
  return *r.net;
}

/// Brute force: every marking as a map, the rule of DESIGN.md applied literally, gates free.
struct Brute {
  std::uint64_t states = 0;
  std::uint64_t edges = 0;
  std::uint64_t dead = 0;
};

Brute brute_force(const net::Net& net, net::Semantics sem) {
  using M = std::map<std::string, std::uint32_t>;
  auto tokens = [](const M& m, const std::string& p) {
    auto it = m.find(p);
    return it == m.end() ? 0U : it->second;
  };
  M m0;
  for (const auto& p : net.places) m0[p.id] = p.tokens;
  std::set<M> seen{m0};
  std::vector<M> todo{m0};
  Brute b;
  while (!todo.empty()) {
    M m = todo.back();
    todo.pop_back();
    bool any = false;
    for (const auto& t : net.transitions) {
      bool ok = true;
      for (const auto& a : t.inputs) ok = ok && tokens(m, a.place) >= a.weight;
      for (const auto& a : t.reads) ok = ok && tokens(m, a.place) >= a.weight;
      for (const auto& g : t.permissive) {
        if (g.text.rfind("place:", 0) == 0) ok = ok && tokens(m, g.text.substr(6)) > 0;
      }
      for (const auto& g : t.inhibitive) {
        if (g.text.rfind("place:", 0) == 0) ok = ok && tokens(m, g.text.substr(6)) == 0;
      }
      if (sem == net::Semantics::CE) {
        for (const auto& a : t.outputs) {
          const bool also_input = std::any_of(t.inputs.begin(), t.inputs.end(),
                                              [&](const net::Arc& i) { return i.place == a.place; });
          ok = ok && (also_input || tokens(m, a.place) + a.weight <= net.find_place(a.place)->capacity);
        }
      }
      if (!ok) continue;
      any = true;
      ++b.edges;
      M next = m;
      for (const auto& a : t.inputs) next[a.place] -= a.weight;
      for (const auto& a : t.outputs) next[a.place] += a.weight;
      if (seen.insert(next).second) todo.push_back(next);
    }
    if (!any) ++b.dead;
  }
  b.states = seen.size();
  return b;
}

AnalysisReport analyse(const net::Net& net, net::Semantics sem, AnalysisOptions options = {}) {
  return analyze(*compile(net, sem), options);
}

// Paper Fig. 9: two robots take two shared resources in opposite order (tests/support).
constexpr const char* FIG9 = test::TWO_ROBOT_DEADLOCK;

TEST(Analysis, Fig9DeadlocksWithTheShortestWitness) {
  const net::Net net = net_from(FIG9);
  const auto sut = analyse(net, net::Semantics::CE);
  const auto brute = brute_force(net, net::Semantics::CE);
  EXPECT_EQ(sut.states, 6U);
  EXPECT_EQ(sut.edges, 8U);
  EXPECT_EQ(sut.states, brute.states);
  EXPECT_EQ(sut.edges, brute.edges);
  EXPECT_EQ(sut.deadlock_count, brute.dead);
  ASSERT_TRUE(sut.deadlock.has_value());
  EXPECT_TRUE(*sut.deadlock);
  ASSERT_EQ(sut.deadlocks.size(), 1U);
  EXPECT_EQ(sut.deadlocks[0].witness.size(), 2U);
  EXPECT_EQ(sut.deadlocks[0].marking, (std::map<std::string, std::uint32_t>{{"r1_hasA", 1}, {"r2_hasB", 1}}));
  EXPECT_FALSE(*sut.live);
  EXPECT_TRUE(*sut.quasi_live);
  EXPECT_FALSE(*sut.reversible);
  EXPECT_TRUE(*sut.safe);
  EXPECT_TRUE(sut.contact.empty());
  EXPECT_TRUE(sut.token_free_loops.empty());
}

TEST(Analysis, Fig9InvariantsProveTheMutexAndFindBothCycles) {
  const auto sut = analyse(net_from(FIG9), net::Semantics::CE);
  EXPECT_TRUE(sut.p_invariants.complete);
  EXPECT_EQ(sut.p_invariants.invariants.size(), 4U);
  for (const auto& inv : sut.p_invariants.invariants) EXPECT_EQ(inv.tokens, 1);
  EXPECT_EQ(sut.t_invariants.invariants.size(), 2U);
  ASSERT_EQ(sut.mutex.size(), 1U);
  EXPECT_EQ(sut.mutex[0].place, "A");
  EXPECT_TRUE(sut.mutex[0].proved);
  EXPECT_EQ(sut.mutex[0].excluded, (std::vector<std::string>{"r1_hasA", "r1_hasAB", "r2_hasBA"}));
}

TEST(Analysis, BehaviouralConflictHasAWitness) {
  const auto sut = analyse(net_from(FIG9), net::Semantics::CE);
  auto a = std::find_if(sut.conflicts.begin(), sut.conflicts.end(), [](const Conflict& c) { return c.place == "A"; });
  ASSERT_NE(a, sut.conflicts.end());
  EXPECT_EQ(a->transitions, (std::vector<std::string>{"r1_takeA", "r2_takeA"}));
  ASSERT_TRUE(a->behavioural.has_value());
  EXPECT_TRUE(*a->behavioural);
  ASSERT_TRUE(a->witness);
  EXPECT_EQ(a->witness->witness, (std::vector<std::string>{"r2_takeB"}));
}

// A carrying cycle whose steps wait on device gates: with the gates free it is live and deadlock-free.
constexpr const char* CARRY = R"(
net: carry
places:
  - {id: waiting, tokens: 1}
  - grasping
  - moving
  - back
transitions:
  - {id: start, in: [waiting], out: [grasping], permissive: [operator.start]}
  - {id: grasped, in: [grasping], out: [moving], permissive: [hand.closed]}
  - {id: arrived, in: [moving], out: [back], permissive: [mobile.at_depot], inhibitive: [alarm.obstacle]}
  - {id: returned, in: [back], out: [waiting]}
)";

TEST(Analysis, CarryingTaskIsLiveAndDeadlockFreeWithItsGatesFree) {
  const auto sut = analyse(net_from(CARRY), net::Semantics::CE);
  EXPECT_EQ(sut.states, 4U);
  EXPECT_FALSE(*sut.deadlock);
  EXPECT_TRUE(*sut.live);
  EXPECT_TRUE(*sut.reversible);
  EXPECT_EQ(sut.t_invariants.invariants.size(), 1U);
}

TEST(Analysis, AFixedGateMakesADeadlockThatNamesIt) {
  AnalysisOptions options;
  options.fixed_gates["alarm.obstacle"] = true;
  const auto sut = analyse(net_from(CARRY), net::Semantics::CE, options);
  EXPECT_TRUE(*sut.deadlock);
  ASSERT_EQ(sut.deadlocks.size(), 1U);
  EXPECT_EQ(sut.deadlocks[0].witness, (std::vector<std::string>{"start", "grasped"}));
  EXPECT_EQ(sut.deadlocks[0].waits_on, (std::vector<std::string>{"!alarm.obstacle"}));
  EXPECT_EQ(*sut.dead_transitions, (std::vector<std::string>{"arrived", "returned"}));
}

// The arm drops parts into a one-slot buffer; the ce rule blocks a second drop while the buffer is full.
constexpr const char* BUFFER = R"(
net: buffer
places:
  - {id: stock, tokens: 2, capacity: 2}
  - {id: arm_free, tokens: 1}
  - holding
  - buffer
  - {id: machine_free, tokens: 1}
  - machining
transitions:
  - {id: pick, in: [stock, arm_free], out: [holding]}
  - {id: drop, in: [holding], out: [buffer, arm_free]}
  - {id: load, in: [buffer, machine_free], out: [machining]}
  - {id: done, in: [machining], out: [machine_free]}
)";

TEST(Analysis, CeRuleReportsContactWhenASecondPartMeetsAFullBuffer) {
  const net::Net net = net_from(BUFFER);
  const auto ce = analyse(net, net::Semantics::CE);
  const auto pt = analyse(net, net::Semantics::PT);
  EXPECT_EQ(ce.states, brute_force(net, net::Semantics::CE).states);
  EXPECT_EQ(pt.states, brute_force(net, net::Semantics::PT).states);
  EXPECT_EQ(ce.edges, brute_force(net, net::Semantics::CE).edges);
  EXPECT_EQ(pt.edges, brute_force(net, net::Semantics::PT).edges);
  EXPECT_NE(ce.states, pt.states);
  EXPECT_GT(ce.contact_count, 0U);
  ASSERT_FALSE(ce.contact.empty());
  EXPECT_EQ(ce.contact[0].transition, "drop");
  EXPECT_EQ(ce.contact[0].full_places, (std::vector<std::string>{"buffer"}));
  EXPECT_EQ(ce.contact[0].witness, (std::vector<std::string>{"pick", "drop", "pick"}));
  EXPECT_TRUE(pt.contact.empty());
  EXPECT_FALSE(*pt.safe);
  EXPECT_EQ(pt.max_tokens_per_place.at("buffer"), 2U);
}

TEST(Analysis, UnboundedPlaceIsReportedWithItsPump) {
  const net::Net net = net_from(R"(
semantics: pt
places:
  - {id: on, tokens: 1}
  - q
transitions:
  - {id: start, in: [on], out: [on, q]}
  - {id: eat, in: [q], out: []}
)");
  const auto sut = analyse(net, net::Semantics::PT);
  ASSERT_TRUE(sut.unbounded);
  EXPECT_EQ(sut.unbounded->places, (std::vector<std::string>{"q"}));
  EXPECT_TRUE(sut.unbounded->prefix.empty());
  EXPECT_EQ(sut.unbounded->pump, (std::vector<std::string>{"start"}));
  EXPECT_TRUE(sut.partial);
  EXPECT_FALSE(*sut.safe);
  EXPECT_FALSE(sut.live.has_value());
}

TEST(Analysis, MaxStatesGivesAPartialReportWithoutGuesses) {
  AnalysisOptions options;
  options.max_states = 3;
  const auto sut = analyse(net_from(FIG9), net::Semantics::CE, options);
  EXPECT_TRUE(sut.partial);
  EXPECT_EQ(sut.states, 3U);
  EXPECT_FALSE(sut.live.has_value());
  EXPECT_FALSE(sut.reversible.has_value());
  EXPECT_FALSE(sut.deadlock.has_value());
  EXPECT_FALSE(sut.safe.has_value());
}

TEST(Analysis, TokenFreeLoopIsFound) {
  const net::Net net = net_from(R"(
places:
  - {id: run, tokens: 1}
  - wait_a
  - wait_b
  - done
transitions:
  - {id: go, in: [run], out: [done]}
  - {id: a_to_b, in: [wait_a], out: [wait_b]}
  - {id: b_to_a, in: [wait_b], out: [wait_a]}
)");
  const auto sut = analyse(net, net::Semantics::CE);
  ASSERT_EQ(sut.token_free_loops.size(), 1U);
  EXPECT_EQ(sut.token_free_loops[0], (std::vector<std::string>{"wait_a", "wait_b"}));
  EXPECT_EQ(*sut.dead_transitions, (std::vector<std::string>{"a_to_b", "b_to_a"}));
}

TEST(Analysis, WeightedNetMatchesBruteForce) {
  const net::Net net = net_from(R"(
semantics: pt
places:
  - {id: a, tokens: 4}
  - b
  - {id: c, tokens: 1}
transitions:
  - {id: t1, in: [{place: a, weight: 2}], out: [b]}
  - {id: t2, in: [b], read: [c], out: [{place: a, weight: 2}]}
  - {id: t3, in: [b, c], out: [c]}
)");
  const auto sut = analyse(net, net::Semantics::PT);
  const auto brute = brute_force(net, net::Semantics::PT);
  EXPECT_EQ(sut.states, brute.states);
  EXPECT_EQ(sut.edges, brute.edges);
  EXPECT_EQ(sut.deadlock_count, brute.dead);
  EXPECT_EQ(sut.max_tokens_per_place.at("a"), 4U);
}

// Transitions with the same inputs and outputs make one successor in the explorer, with an arc for each enabled
// member: `go_*` each need one place more (their enabled members are read off the marking, though go_2's read
// place starts empty), `back_*` differ in more than one (each is tested), `gated_*` differ by place gates, and
// `weighted_*` are a group of the count store. Two threads give the same answers.
TEST(Analysis, TransitionsWithTheSameEffectGiveOneSuccessorAndAnArcEach) {
  const std::string places = R"(
places:
  - {id: idle, tokens: 1}
  - busy
  - {id: r1, tokens: 1}
  - r2
  - {id: r3, tokens: 1}
  - flip
  - more
transitions:
  - {id: go_1, in: [idle], read: [r1], out: [busy]}
  - {id: go_2, in: [idle], read: [r2], out: [busy]}
  - {id: go_3, in: [idle], read: [r3], out: [busy]}
  - {id: back_a, in: [busy], read: [r1, r3], out: [idle]}
  - {id: back_b, in: [busy], read: [r3], out: [idle]}
  - {id: back_c, in: [busy], out: [idle]}
  - {id: to_r2, in: [r1], out: [r2]}
  - {id: to_r1, in: [r2], out: [r1]}
  - {id: gated_1, in: [r3], out: [flip], permissive: ["place:busy"]}
  - {id: gated_2, in: [r3], out: [flip], inhibitive: ["place:r2"]}
  - {id: unflip, in: [flip], out: [r3]}
)";
  for (const net::Semantics sem : {net::Semantics::CE, net::Semantics::PT}) {
    const net::Net net = net_from(std::string(sem == net::Semantics::PT ? "semantics: pt\n" : "") + places);
    const auto sut = analyse(net, sem);
    const auto brute = brute_force(net, sem);
    EXPECT_EQ(sut.states, brute.states) << to_string(sem);
    EXPECT_EQ(sut.edges, brute.edges) << to_string(sem);
    EXPECT_EQ(sut.deadlock_count, brute.dead) << to_string(sem);
    // Every member fires somewhere, so each has arcs of its own in the graph.
    EXPECT_TRUE(*sut.quasi_live) << to_string(sem);
    EXPECT_EQ(*sut.dead_transitions, std::vector<std::string>{}) << to_string(sem);
    EXPECT_TRUE(*sut.live) << to_string(sem);
    AnalysisOptions two;
    two.threads = 2;
    const auto parallel = analyse(net, sem, two);
    EXPECT_EQ(parallel.states, sut.states) << to_string(sem);
    EXPECT_EQ(parallel.edges, sut.edges) << to_string(sem);
    EXPECT_EQ(*parallel.dead_transitions, std::vector<std::string>{}) << to_string(sem);
  }
  const net::Net weighted = net_from(R"(
semantics: pt
places:
  - {id: a, tokens: 2}
  - {id: b, tokens: 1}
  - c
  - never
transitions:
  - {id: weighted_1, in: [{place: a, weight: 2}], read: [b], out: [c]}
  - {id: weighted_2, in: [{place: a, weight: 2}], out: [c]}
  - {id: weighted_3, in: [{place: a, weight: 2}], read: [never], out: [c]}
  - {id: undo, in: [c], out: [{place: a, weight: 2}]}
)");
  const auto sut = analyse(weighted, net::Semantics::PT);
  const auto brute = brute_force(weighted, net::Semantics::PT);
  EXPECT_EQ(sut.states, brute.states);
  EXPECT_EQ(sut.edges, brute.edges);
  EXPECT_EQ(*sut.dead_transitions, (std::vector<std::string>{"weighted_3"}));
}

TEST(Analysis, JsonHasTheKeysOfTheIssue) {
  const std::string sut = to_json(analyse(net_from(FIG9), net::Semantics::CE));
  for (const char* key : {"states", "edges", "max_tokens_per_place", "max_tokens_per_marking", "safe", "partial",
                          "deadlock", "deadlock_count", "deadlocks", "live", "quasi_live", "dead_transitions",
                          "reversible", "stable_marking", "contact", "conflicts", "token_free_loops",
                          "p_invariants", "t_invariants", "witness", "waits_on"}) {
    EXPECT_NE(sut.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
}

TEST(Analysis, NetWithoutPlacesHasOneMarking) {
  const net::Net net = net_from("net: empty\nplaces: []\ntransitions: []\n");
  const auto sut = analyse(net, net::Semantics::PT);
  EXPECT_EQ(sut.states, 1U);
  EXPECT_EQ(sut.edges, 0U);
  EXPECT_TRUE(*sut.deadlock);
}

TEST(Analysis, SourceTransitionWithoutPlacesIsAnEdgeBackToTheSameMarking) {
  const net::Net net = net_from("semantics: pt\nplaces: []\ntransitions:\n  - {id: tick}\n");
  const auto sut = analyse(net, net::Semantics::PT);
  EXPECT_EQ(sut.states, 1U);
  EXPECT_EQ(sut.edges, 1U);
  EXPECT_TRUE(*sut.live);
}

net::Net paper_net(const std::string& file) {
  auto r = net::load_net(std::string(CELLNET_SOURCE_DIR) + "/nets/" + file);
  EXPECT_TRUE(r.ok()) << r.diagnostics.to_string();
  return r.ok() ? *r.net : net::Net{};
}

TEST(PaperNets, CarryingTaskIsDeadlockFreeAndLiveWithItsGatesFree) {
  const net::Net net = paper_net("carrying.yaml");
  const auto sut = analyse(net, net::Semantics::CE);
  const auto brute = brute_force(net, net::Semantics::CE);
  EXPECT_EQ(sut.states, brute.states);
  EXPECT_EQ(sut.edges, brute.edges);
  EXPECT_EQ(brute.dead, 0U);
  EXPECT_FALSE(*sut.deadlock);
  EXPECT_TRUE(*sut.live);
  EXPECT_TRUE(*sut.reversible);
  EXPECT_TRUE(*sut.safe);
  EXPECT_TRUE(sut.contact.empty());
  for (const auto& m : sut.mutex) EXPECT_TRUE(m.proved) << m.place;
}

TEST(PaperNets, Fig9LoopWithoutTokenDeadlocksAndShowsTheTokenFreeLoop) {
  for (const char* file : {"fig09a_loop_without_token.yaml", "fig09b_loop_parallel.yaml"}) {
    const net::Net net = paper_net(file);
    const auto sut = analyse(net, net::Semantics::CE);
    const auto brute = brute_force(net, net::Semantics::CE);
    EXPECT_EQ(sut.states, brute.states) << file;
    EXPECT_EQ(sut.edges, brute.edges) << file;
    EXPECT_EQ(sut.deadlock_count, brute.dead) << file;
    EXPECT_TRUE(*sut.deadlock) << file;
    ASSERT_EQ(sut.token_free_loops.size(), 1U) << file;
    EXPECT_EQ(sut.token_free_loops[0], (std::vector<std::string>{"part_placed", "fixture_cleared"})) << file;
  }
}

TEST(PaperNets, EveryPaperNetAgreesWithBruteForce) {
  for (const auto& entry : std::filesystem::directory_iterator(std::string(CELLNET_SOURCE_DIR) + "/nets")) {
    if (entry.path().extension() != ".yaml") continue;
    auto r = net::load_net(entry.path().string());
    if (!r.ok() || r.net->interface) continue;  // subnets are checked inside the nets that use them
    for (net::Semantics sem : {net::Semantics::CE, net::Semantics::PT}) {
      const auto sut = analyse(*r.net, sem);
      if (sut.partial) continue;
      const auto brute = brute_force(*r.net, sem);
      EXPECT_EQ(sut.states, brute.states) << entry.path() << " " << to_string(sem);
      EXPECT_EQ(sut.edges, brute.edges) << entry.path() << " " << to_string(sem);
      EXPECT_EQ(sut.deadlock_count, brute.dead) << entry.path() << " " << to_string(sem);
    }
  }
}

TEST(StateSpace, BaselineAgreesWithTheExplorer) {
  const auto net = compile(net_from(FIG9), net::Semantics::PT);
  const auto sut = StateSpace::explore(*net, ExploreOptions{});
  const auto [states, edges] = bench::explore_baseline(*net);
  EXPECT_EQ(sut.state_count(), states);
  EXPECT_EQ(sut.edge_count(), edges);
  EXPECT_TRUE(sut.bit_store());
}

}  // namespace
}  // namespace cellnet::analysis
