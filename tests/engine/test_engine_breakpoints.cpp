// SPDX-License-Identifier: Apache-2.0
// The engine's breakpoint hook: it holds before the chosen transition fires, fires it after resume(), and the
// firing order is the one without the breakpoint.
#include <gtest/gtest.h>

#include <algorithm>

#include "cellnet/engine/engine.hpp"
#include "engine_events.hpp"
#include "net_text.hpp"

namespace cellnet::engine {
namespace {

using test::compile_text;

/// Two transitions in conflict on `a` under round-robin, and a chain after them.
const char* const CONFLICT = R"(
arbitration: {policy: round-robin}
places: [{id: a, tokens: 1}, b, c, d]
transitions:
  - {id: left, in: [a], out: [b]}
  - {id: right, in: [a], out: [c]}
  - {id: from_b, in: [b], out: [a]}
  - {id: from_c, in: [c], out: [d]}
  - {id: again, in: [d], out: [a]}
)";

using Log = test::EngineEvents;

TEST(EngineBreakpoints, EngineHoldsBeforeTheTransitionAndFiresItAfterResume) {
  auto net = compile_text(CONFLICT);
  Engine plain(net);
  Log without(plain);
  plain.run(20);
  const auto first_from_c = std::find(without.fired().begin(), without.fired().end(), "from_c");
  ASSERT_NE(first_from_c, without.fired().end());

  Engine sut(net);
  Log log(sut);
  const auto from_c = static_cast<net::TransitionId>(net->find_transition("from_c"));
  sut.set_breakpoint(from_c, true);
  sut.run(20);
  EXPECT_EQ(log.fired(), std::vector<std::string>(without.fired().begin(), first_from_c));  // all before from_c
  EXPECT_EQ(sut.held(), static_cast<std::int64_t>(from_c));
  EXPECT_FALSE(sut.step());
  EXPECT_FALSE(sut.quiescent());
  EXPECT_EQ(log.holds(), (std::vector<std::string>{"held from_c"}));
  EXPECT_TRUE(sut.resume());
  EXPECT_FALSE(sut.resume());
  EXPECT_TRUE(sut.step());
  EXPECT_EQ(log.fired().back(), "from_c");
  EXPECT_EQ(sut.held(), -1);
}

TEST(EngineBreakpoints, FiringOrderIsTheSameWithAndWithoutABreakpoint) {
  auto net = compile_text(CONFLICT);
  Engine plain(net);
  Log without(plain);
  plain.run(30);

  Engine sut(net);
  Log with(sut);
  sut.set_breakpoint(static_cast<net::TransitionId>(net->find_transition("again")), true);
  while (with.fired().size() < 30) {
    sut.run(30 - with.fired().size());
    if (!sut.resume()) break;
  }
  EXPECT_EQ(with.fired(), without.fired());
  EXPECT_FALSE(with.holds().empty());
}

TEST(EngineBreakpoints, DisarmedBreakpointNoLongerHolds) {
  auto net = compile_text(CONFLICT);
  Engine sut(net);
  const auto left = static_cast<net::TransitionId>(net->find_transition("left"));
  sut.set_breakpoint(left, true);
  EXPECT_EQ(sut.run(5), 0U);
  EXPECT_TRUE(sut.resume());
  sut.set_breakpoint(left, false);
  EXPECT_EQ(sut.run(10), 10U);
  EXPECT_EQ(sut.held(), -1);
}

}  // namespace
}  // namespace cellnet::engine
