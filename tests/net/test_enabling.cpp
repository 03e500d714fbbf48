// SPDX-License-Identifier: Apache-2.0
// The one enabling rule (paper eq. 1 with capacities, weights, read arcs and gates): each clause refuses on its
// own, and the refusals name the clause and the arc or gate.
#include "cellnet/net/enabling.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace cellnet::net {
namespace {

// Places: 0 input (weight 2), 1 read, 2 output (capacity 1), 3 permissive place gate, 4 inhibitive place gate,
// 5 a weighted side loop (consumed 1, produced 2, capacity 1). Signals: 0 permissive, 1 inhibitive.
const std::vector<WeightedPlace> INPUTS{{0, 2}, {5, 1}};
const std::vector<WeightedPlace> READS{{1, 1}};
const std::vector<WeightedPlace> OUTPUTS{{2, 1}, {5, 2}};
const std::vector<CompiledGate> PERMISSIVE{{GateKind::PLACE, 3}, {GateKind::SIGNAL, 0}};
const std::vector<CompiledGate> INHIBITIVE{{GateKind::PLACE, 4}, {GateKind::SIGNAL, 1}};
const std::vector<std::uint32_t> CAPACITY{UNBOUNDED, UNBOUNDED, 1, UNBOUNDED, UNBOUNDED, 1};

const TransitionArcs SUT{INPUTS, READS, OUTPUTS, PERMISSIVE, INHIBITIVE};

/// A marking and signal values under which every clause holds.
struct World {
  std::vector<std::uint32_t> tokens{2, 1, 0, 1, 0, 1};
  std::vector<bool> signals{true, false};

  /// The signal gates' view of `signals`.
  struct Agrees {
    const World* world;
    bool operator()(const CompiledGate& g, bool wanted) const { return world->signals[g.index] == wanted; }
  };
  [[nodiscard]] Agrees agrees() const { return {this}; }

  [[nodiscard]] bool enabled() const { return net::enabled(SUT, tokens, CAPACITY, agrees()); }
  [[nodiscard]] std::vector<std::pair<Clause, std::uint32_t>> refusals() const {
    std::vector<std::pair<Clause, std::uint32_t>> out;
    each_refusal(SUT, tokens, CAPACITY, agrees(), [&](Clause c, std::uint32_t i) {
      out.emplace_back(c, i);
      return true;
    });
    return out;
  }
};

using Refusals = std::vector<std::pair<Clause, std::uint32_t>>;

TEST(Enabling, TransitionIsEnabledWhenEveryClauseHolds) {
  const World sut;
  EXPECT_TRUE(sut.enabled());
  EXPECT_TRUE(sut.refusals().empty());
}

/// One clause broken, everything else as in World: the name, what breaks it, and the one refusal expected.
struct BrokenClause {
  const char* name;
  void (*breaks)(World&);
  Clause clause;
  std::uint32_t index;
};

class EnablingClause : public ::testing::TestWithParam<BrokenClause> {};

TEST_P(EnablingClause, RefusesTheTransitionOnItsOwn) {
  World sut;
  GetParam().breaks(sut);
  EXPECT_FALSE(sut.enabled());
  EXPECT_EQ(sut.refusals(), (Refusals{{GetParam().clause, GetParam().index}}));
}

INSTANTIATE_TEST_SUITE_P(
    EachClause, EnablingClause,
    ::testing::Values(
        BrokenClause{"InputHoldsFewerTokensThanItsWeight", [](World& w) { w.tokens[0] = 1; }, Clause::INPUT_SHORT, 0},
        BrokenClause{"ReadPlaceIsEmpty", [](World& w) { w.tokens[1] = 0; }, Clause::READ_SHORT, 0},
        BrokenClause{"OutputPlaceIsFull", [](World& w) { w.tokens[2] = 1; }, Clause::OUTPUT_FULL, 0},
        BrokenClause{"PermissivePlaceGateIsEmpty", [](World& w) { w.tokens[3] = 0; }, Clause::PERMISSIVE_FALSE, 0},
        BrokenClause{"PermissiveSignalIsFalse", [](World& w) { w.signals[0] = false; }, Clause::PERMISSIVE_FALSE, 1},
        BrokenClause{"InhibitivePlaceGateIsMarked", [](World& w) { w.tokens[4] = 1; }, Clause::INHIBITIVE_TRUE, 0},
        BrokenClause{"InhibitiveSignalIsTrue", [](World& w) { w.signals[1] = true; }, Clause::INHIBITIVE_TRUE, 1}),
    [](const ::testing::TestParamInfo<BrokenClause>& clause) { return std::string(clause.param.name); });

TEST(Enabling, AnOutputTheTransitionAlsoConsumesNeedsNoRoom) {
  World sut;
  sut.tokens[5] = 1;  // 1 + 2 is over capacity 1, but the place is consumed by the same firing
  EXPECT_TRUE(sut.enabled());
}

TEST(Enabling, EveryRefusingClauseIsReportedInTheRulesOrder) {
  World sut;
  sut.tokens = {0, 0, 1, 0, 1, 1};
  sut.signals = {false, true};
  EXPECT_EQ(sut.refusals(), (Refusals{{Clause::INPUT_SHORT, 0},
                                      {Clause::READ_SHORT, 0},
                                      {Clause::OUTPUT_FULL, 0},
                                      {Clause::PERMISSIVE_FALSE, 0},
                                      {Clause::PERMISSIVE_FALSE, 1},
                                      {Clause::INHIBITIVE_TRUE, 0},
                                      {Clause::INHIBITIVE_TRUE, 1}}));
}

TEST(Enabling, RefusalsStopWhenTheCallbackSaysSo) {
  World sut;
  sut.tokens = {0, 0, 1, 0, 1, 1};
  int calls = 0;
  EXPECT_FALSE(each_refusal(SUT, sut.tokens, CAPACITY, sut.agrees(), [&](Clause, std::uint32_t) {
    ++calls;
    return false;
  }));
  EXPECT_EQ(calls, 1);
}

TEST(Enabling, FreeSignalsTakeWhateverValueTheTransitionNeeds) {
  World sut;
  sut.signals = {false, true};
  EXPECT_FALSE(sut.enabled());
  EXPECT_TRUE(enabled(SUT, sut.tokens, CAPACITY, FreeSignals{}));
}

}  // namespace
}  // namespace cellnet::net
