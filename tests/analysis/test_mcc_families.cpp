// SPDX-License-Identifier: Apache-2.0
// The contest's families built for any parameter (issue 18 item 8, tests/support/mcc_families.hpp): the
// generator gives back every instance ../shared/mcc ships, the closed forms count their states, and on
// instances far too big to enumerate the reduced search answers the deadlock question (a dead marking's witness
// fires on the generated net and ends dead; where there is none the answer is complete, not partial).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/load.hpp"
#include "mcc_families.hpp"
#include "mcc_suite.hpp"
#include "reduction_tests.hpp"

namespace cellnet::test {
namespace {

/// The build tree's folder for generated instances (never the source tree).
std::filesystem::path generated_dir() { return std::filesystem::path(CELLNET_BINARY_DIR) / "tests" / "mcc_generated"; }

/// A net as sets: place -> initial tokens, transition -> its input, output and read arcs with weights.
struct Shape {
  using Arcs = std::multiset<std::pair<std::string, std::uint32_t>>;
  std::map<std::string, std::uint32_t> places;
  std::map<std::string, std::tuple<Arcs, Arcs, Arcs>> transitions;
};

Shape shape_of(const net::Net& n) {
  Shape s;
  for (const auto& p : n.places) s.places[p.id] = p.tokens;
  const auto arcs = [](const std::vector<net::Arc>& list) {
    Shape::Arcs out;
    for (const auto& a : list) out.emplace(a.place, a.weight);
    return out;
  };
  for (const auto& t : n.transitions) s.transitions[t.id] = {arcs(t.inputs), arcs(t.outputs), arcs(t.reads)};
  return s;
}

/// The shipped models of the families, with their state counts from answers.tsv.
std::vector<std::pair<MccInstance, std::string>> shipped_instances() {
  std::vector<std::pair<MccInstance, std::string>> out;
  for (auto& row : mcc_table("answers.tsv")) {
    if (auto instance = parse_mcc_instance(row["model"])) out.emplace_back(*instance, row["states"]);
  }
  return out;
}

TEST(MccFamilies, InstanceNamesReadBackAndOthersAreRefused) {
  const auto res = parse_mcc_instance("ResAllocation-PT-R050C002");
  ASSERT_TRUE(res.has_value());
  EXPECT_EQ(res->r, 50U);
  EXPECT_EQ(res->c, 2U);
  EXPECT_EQ(mcc_instance_name(*res), "ResAllocation-PT-R050C002");
  const auto shared = parse_mcc_instance("SharedMemory-PT-000100");
  ASSERT_TRUE(shared.has_value());
  EXPECT_EQ(shared->c, 100U);
  for (const char* other : {"Dekker-PT-010", "SharedMemory-PT-10", "SharedMemory-PT-000001", "ResAllocation-PT-R0x0C002",
                            "ResAllocation-PT-R000C002"}) {
    EXPECT_FALSE(parse_mcc_instance(other).has_value()) << other;
  }
}

TEST(MccFamilies, TheGeneratorReproducesEveryShippedInstance) {
  const auto shipped = shipped_instances();
  if (shipped.empty()) GTEST_SKIP() << "MCC suite not found at " << mcc_dir();
  EXPECT_GE(shipped.size(), 7U);  // ResAllocation R002C002 .. R020C002, SharedMemory 000005 and 000010
  for (const auto& [instance, states] : shipped) {
    const auto name = mcc_instance_name(instance);
    SCOPED_TRACE(name);
    const auto contest = net::load_net(mcc_dir() + "/models/" + name + ".pnml");
    const auto generated = net::load_net(write_mcc_instance(instance, generated_dir()));
    ASSERT_TRUE(contest.ok()) << contest.diagnostics.to_string();
    ASSERT_TRUE(generated.ok()) << generated.diagnostics.to_string();
    const auto want = shape_of(*contest.net);
    const auto got = shape_of(*generated.net);
    EXPECT_EQ(got.places, want.places);
    EXPECT_EQ(got.transitions.size(), want.transitions.size());
    for (const auto& [id, arcs] : want.transitions) {
      const auto it = got.transitions.find(id);
      ASSERT_NE(it, got.transitions.end()) << "transition " << id << " not generated";
      EXPECT_TRUE(it->second == arcs) << "transition " << id << " has other arcs";
    }
  }
}

TEST(MccFamilies, TheClosedFormsCountTheShippedInstancesStates) {
  const auto shipped = shipped_instances();
  if (shipped.empty()) GTEST_SKIP() << "MCC suite not found at " << mcc_dir();
  std::size_t counted = 0;
  for (const auto& [instance, states] : shipped) {
    const auto estimate = mcc_instance_states(instance);
    if (!estimate) continue;  // ResAllocation with C > 2: no closed form
    EXPECT_EQ(*estimate, std::stod(states)) << mcc_instance_name(instance);
    ++counted;
  }
  EXPECT_GE(counted, 6U);
}

/// The instances of the benchmarks that no search can enumerate here: the closed form's states times the
/// store's bytes per state (its packed marking alone) are far beyond this machine's 24 GiB.
class MccTooBig : public ::testing::TestWithParam<std::string> {};

TEST_P(MccTooBig, TheReducedSearchAnswersTheDeadlockQuestion) {
  const auto instance = parse_mcc_instance(GetParam());
  ASSERT_TRUE(instance.has_value());
  const auto loaded = net::load_net(write_mcc_instance(*instance, generated_dir()));
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  const auto net = net::compile(*loaded.net, net::Semantics::PT);
  const auto states = mcc_instance_states(*instance);
  ASSERT_TRUE(states.has_value());
  const double packed_bytes = std::ceil(static_cast<double>(net->place_count()) / 8);
  EXPECT_GT(*states * packed_bytes, 24.0 * 1024 * 1024 * 1024) << "small enough to enumerate";

  auto options = asking(analysis::question::DEADLOCK, true, true);
  options.max_states = 5'000'000;  // bounded: the reduced search needs a few thousand
  const auto report = analysis::analyze(*net, options);
  ASSERT_TRUE(report.deadlock.has_value()) << "undecided after " << report.states << " states";
  EXPECT_LT(report.states, 1'000'000U);
  if (instance->family == MccInstance::Family::RES_ALLOCATION) {
    // A dead marking: its witness is a firing sequence of the generated (original) net and ends dead.
    ASSERT_EQ(report.deadlock, true);
    ASSERT_FALSE(report.deadlocks.empty());
    const auto end = replay(*net, report.deadlocks.front().witness);
    EXPECT_TRUE(pt_dead(*net, end));
  } else {
    // SharedMemory has none (README, "Contest models too big to enumerate"), and the search said so whole.
    EXPECT_EQ(report.deadlock, false);
    EXPECT_FALSE(report.partial);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, MccTooBig,
                         ::testing::Values("ResAllocation-PT-R050C002", "ResAllocation-PT-R100C002",
                                           "SharedMemory-PT-000100"),
                         mcc_test_name);

}  // namespace
}  // namespace cellnet::test
