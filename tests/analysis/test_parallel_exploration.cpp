// SPDX-License-Identifier: Apache-2.0
// `--threads N`: several threads expand the states, the numbering, arcs and witnesses stay those of one thread.
#include <gtest/gtest.h>

#include <atomic>

#include "cellnet/analysis/composition.hpp"
#include "cellnet/analysis/decomposition.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/io/yaml_reader.hpp"
#include "test_paths.hpp"

namespace cellnet::analysis {
namespace {

/// The carrying task split between the arm and the mobile robot, composed: 2,170,368 states and 17 million arcs,
/// handshakes in flight.
std::shared_ptr<const net::CompiledNet> composed_carrying() {
  auto loaded = net::load_net(test::source_path("nets/carrying.yaml"));
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  for (auto& p : loaded.net->places) {
    if (p.controller != "arm") p.controller = "mobile";
  }
  auto split = decompose(*loaded.net);
  EXPECT_TRUE(split.ok()) << split.diagnostics.to_string();
  base::Diagnostics diagnostics;
  auto net = compose(split.decomposition->parts, split.decomposition->controllers, "carrying", diagnostics);
  EXPECT_TRUE(net.has_value()) << diagnostics.to_string();
  return compile(*net);
}

StateSpace explore_with(const net::CompiledNet& net, unsigned threads, std::uint64_t max_states = 0,
                        bool keep = true) {
  ExploreOptions options;
  options.threads = threads;
  options.keep_graph = keep;
  options.keep_parents = keep;
  options.max_states = max_states;
  return StateSpace::explore(net, options);
}

/// States [0, count) of both have the same markings.
void expect_same_markings(const StateSpace& a, const StateSpace& b, std::uint64_t count) {
  std::vector<std::uint32_t> ma;
  std::vector<std::uint32_t> mb;
  for (StateId s = 0; s < count; ++s) {
    a.marking(s, ma);
    b.marking(s, mb);
    ASSERT_EQ(ma, mb) << "state " << s;
  }
}

/// The same states, numbered alike, and as many arcs (searches that kept neither arcs nor parents).
void expect_same_states(const StateSpace& a, const StateSpace& b) {
  ASSERT_EQ(a.state_count(), b.state_count());
  ASSERT_EQ(a.edge_count(), b.edge_count());
  EXPECT_EQ(a.partial(), b.partial());
  expect_same_markings(a, b, a.state_count());
}

void expect_same_graph(const StateSpace& a, const StateSpace& b) {
  ASSERT_NO_FATAL_FAILURE(expect_same_states(a, b));
  ASSERT_EQ(a.expanded_count(), b.expanded_count());
  for (StateId s = 0; s < a.state_count(); ++s) {
    // The same tree gives every state the same witness; a few are rebuilt whole as well (each costs its depth).
    if (s == 0) continue;
    ASSERT_EQ(a.parent(s), b.parent(s)) << "state " << s;
    ASSERT_EQ(a.parent_transition(s), b.parent_transition(s)) << "state " << s;
    if (s % 1024 == 0 || s + 1 == a.state_count()) {
      ASSERT_EQ(a.witness(s), b.witness(s)) << "state " << s;
    }
  }
  for (StateId s = 0; s < a.expanded_count(); ++s) {
    ASSERT_EQ(a.edge_begin(s), b.edge_begin(s));
    for (auto e = a.edge_begin(s); e < a.edge_begin(s + 1); ++e) {
      ASSERT_EQ(a.edge_target(e), b.edge_target(e));
      ASSERT_EQ(a.edge_transition(e), b.edge_transition(e));
    }
  }
}

// Its first 200,000 states: the whole graph takes seconds per search, a minute under ASan, and adds no case.
TEST(ParallelExploration, TwoAndThreeThreadsGiveTheGraphOfOneThread) {
  const auto net = composed_carrying();
  const StateSpace one = explore_with(*net, 1, 200'000);
  ASSERT_EQ(one.state_count(), 200'000U);
  expect_same_graph(one, explore_with(*net, 2, 200'000));
  expect_same_graph(one, explore_with(*net, 3, 200'000));
}

/// `n` switches, each on or off, flipped one at a time: 2^n states, whose breadth-first levels (the states with
/// k switches on) are up to C(n, n/2) wide, and each new state is reached from k others at once.
std::shared_ptr<const net::CompiledNet> switches(int n) {
  std::string yaml = "net: switches\nsemantics: pt\nplaces:\n";
  for (int i = 0; i < n; ++i) {
    yaml += "  - {id: off" + std::to_string(i) + ", tokens: 1}\n  - on" + std::to_string(i) + "\n";
  }
  yaml += "transitions:\n";
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i);
    yaml += "  - {id: up" + k + ", in: [off" + k + "], out: [on" + k + "]}\n";
    yaml += "  - {id: down" + k + ", in: [on" + k + "], out: [off" + k + "]}\n";
  }
  auto loaded = net::parse_net_yaml(yaml, "switches.yaml");
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  return compile(*loaded.net);
}

// Levels of up to 24,310 states, each new state reached from up to 17 others of its level: the threads share the
// markings out by hash, so most new states are made by both (the first firing one thread meets must win, wherever
// it was made). Four threads: a share is sent successors from three others, in no common order.
TEST(ParallelExploration, AWideLevelReachedFromEveryShareIsNumberedAsOneThreadNumbersIt) {
  const auto net = switches(17);
  const StateSpace one = explore_with(*net, 1);
  ASSERT_EQ(one.state_count(), 1U << 17);
  expect_same_graph(one, explore_with(*net, 2));
  expect_same_graph(one, explore_with(*net, 3));
  expect_same_graph(one, explore_with(*net, 4));
}

// 100,000 falls inside the level of 10 switches on (states 89,846 to 109,293): the threads have made the whole
// level, and must keep only what one thread stores before it meets the state it may not store, with the arcs
// found before it.
TEST(ParallelExploration, TheStateLimitCutsAWideLevelWhereOneThreadStops) {
  const auto net = switches(17);
  for (const bool keep : {true, false}) {
    SCOPED_TRACE(keep ? "with arcs and parents" : "states only");
    const StateSpace one = explore_with(*net, 1, 100'000, keep);
    ASSERT_TRUE(one.hit_limit());
    const StateSpace two = explore_with(*net, 2, 100'000, keep);
    EXPECT_TRUE(two.hit_limit());
    if (keep) {
      expect_same_graph(one, two);
    } else {
      expect_same_states(one, two);
    }
  }
}

TEST(ParallelExploration, AnInterruptedSearchOnTwoThreadsStopsWithTheStatesItStored) {
  const auto net = switches(17);
  std::atomic<bool> interrupt{true};
  ExploreOptions options;
  options.threads = 2;
  options.interrupt = &interrupt;
  const StateSpace space = StateSpace::explore(*net, options);
  EXPECT_EQ(space.stop_reason(), StopReason::INTERRUPTED);
  EXPECT_TRUE(space.partial());
  ASSERT_GE(space.state_count(), 1U);
  EXPECT_LT(space.state_count(), 1U << 17);
  // What it stored is a prefix of one thread's numbering.
  expect_same_markings(space, explore_with(*net, 1, space.state_count(), false), space.state_count());
}

TEST(ParallelExploration, TheStateLimitCutsAtTheSameState) {
  const auto net = composed_carrying();
  const StateSpace one = explore_with(*net, 1, 500);
  EXPECT_TRUE(one.hit_limit());
  expect_same_graph(one, explore_with(*net, 2, 500));
}

/// What on_expanded saw: the states in the order it was told of them, and a digest of their enabled transitions.
struct Expanded {
  std::vector<StateId> states;
  std::uint64_t digest = 0;
};

/// Explores until on_expanded has been told of `stop_at` (it then answers), recording what it was told.
StateSpace explore_until(const net::CompiledNet& net, unsigned threads, StateId stop_at, bool keep, Expanded& seen) {
  ExploreOptions options;
  options.threads = threads;
  options.keep_graph = keep;
  options.keep_parents = keep;
  options.on_expanded = [&](const StateSpace&, StateId s, std::span<const net::TransitionId> enabled) {
    seen.states.push_back(s);
    for (const net::TransitionId t : enabled) seen.digest = seen.digest * 1'000'003U + t + 1;
    return s != stop_at;
  };
  return StateSpace::explore(net, options);
}

// The threads number a whole breadth-first level of new states at once; an answer in the middle of one (state
// 123,457) must leave the states, arcs and parents one thread has when it stops there.
TEST(ParallelExploration, AnAnswerStopsTwoThreadsWhereItStopsOne) {
  const auto net = composed_carrying();
  constexpr StateId STOP_AT = 123'457;
  for (const bool keep : {true, false}) {
    SCOPED_TRACE(keep ? "with arcs and parents" : "states only");
    Expanded seen_one;
    Expanded seen_two;
    const StateSpace one = explore_until(*net, 1, STOP_AT, keep, seen_one);
    const StateSpace two = explore_until(*net, 2, STOP_AT, keep, seen_two);
    ASSERT_EQ(one.stop_reason(), StopReason::ANSWERED);
    EXPECT_EQ(two.stop_reason(), StopReason::ANSWERED);
    ASSERT_EQ(seen_one.states.size(), std::size_t{STOP_AT} + 1);
    EXPECT_EQ(seen_one.states, seen_two.states);
    EXPECT_EQ(seen_one.digest, seen_two.digest);
    ASSERT_GT(one.state_count(), std::uint64_t{STOP_AT} + 1);
    if (keep) {
      expect_same_graph(one, two);
    } else {
      expect_same_states(one, two);
    }
  }
}

TEST(ParallelExploration, AnUnboundedNetIsFoundWithTheSamePump) {
  auto loaded = net::parse_net_yaml(R"(net: pump
semantics: pt
places:
  - {id: a, tokens: 1}
  - b
transitions:
  - {id: grow, in: [a], out: [a, b]}
)",
                               "pump.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  const auto net = compile(*loaded.net);
  const StateSpace one = explore_with(*net, 1);
  const StateSpace two = explore_with(*net, 2);
  ASSERT_TRUE(one.unbounded().has_value());
  ASSERT_TRUE(two.unbounded().has_value());
  EXPECT_EQ(one.unbounded()->pump, two.unbounded()->pump);
  EXPECT_EQ(one.unbounded()->places, two.unbounded()->places);
}

}  // namespace
}  // namespace cellnet::analysis
