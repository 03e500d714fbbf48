// SPDX-License-Identifier: Apache-2.0
// Decomposition by controller (paper section 3, Fig. 11) and the check that the composition of the parts
// reaches the same markings as the original.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <set>
#include <string>

#include "cellnet/analysis/composition.hpp"
#include "cellnet/analysis/decomposition.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/analysis/equivalence.hpp"
#include "cellnet/net/validate.hpp"
#include "net_text.hpp"
#include "racy_shared_transition.hpp"
#include "test_paths.hpp"

namespace cellnet::analysis {
namespace {

net::Net load(const std::string& relative) {
  auto result = net::load_net(test::source_path(relative));
  EXPECT_TRUE(result.ok()) << result.diagnostics.to_string();
  return result.net.value_or(net::Net{});
}

Decomposition split(const net::Net& net) {
  auto result = decompose(net);
  EXPECT_TRUE(result.ok()) << result.diagnostics.to_string();
  return result.decomposition.value_or(Decomposition{});
}

net::Net composed(const Decomposition& d, const std::string& name) {
  base::Diagnostics diagnostics;
  auto net = compose(d.parts, d.controllers, name, diagnostics);
  EXPECT_TRUE(net.has_value()) << diagnostics.to_string();
  return net.value_or(net::Net{});
}

EquivalenceReport equivalence(const net::Net& original, const net::Net& composition) {
  EquivalenceOptions options;
  options.max_states = 1'000'000;
  return check_equivalence(*compile(original), *compile(composition), options);
}

const net::Transition* transition(const net::Net& net, const std::string& id) {
  const net::Transition* t = net.find_transition(id);
  EXPECT_NE(t, nullptr) << id;
  return t;
}

bool has_gate(const std::vector<net::GateRef>& gates, const std::string& text) {
  return std::any_of(gates.begin(), gates.end(), [&](const net::GateRef& g) { return g.text == text; });
}

/// Every arc of every part stays inside the part's own controller; only gates cross.
void expect_local_arcs(const Decomposition& d) {
  for (std::size_t i = 0; i < d.parts.size(); ++i) {
    const net::Net& part = d.parts[i];
    for (const auto& t : part.transitions) {
      for (const auto* arcs : {&t.inputs, &t.outputs, &t.reads}) {
        for (const auto& a : *arcs) {
          const net::Place* p = part.find_place(a.place);
          ASSERT_NE(p, nullptr) << a.place;
          EXPECT_EQ(p->controller, d.controllers[i]) << part.name << ": " << t.id << " -> " << a.place;
        }
      }
    }
    EXPECT_TRUE(validate(part).ok()) << validate(part).to_string();
  }
}

TEST(Decomposition, Fig11aSplitsIntoTheHandshakeOfFig11b) {
  const net::Net original = load("nets/fig11a_shared_transition.yaml");
  const Decomposition sut = split(original);
  ASSERT_EQ(sut.controllers, (std::vector<std::string>{"arm", "mobile"}));
  ASSERT_EQ(sut.shared.size(), 1U);
  EXPECT_EQ(sut.shared[0].transition, "handover");
  EXPECT_EQ(sut.shared[0].leader, "arm");
  expect_local_arcs(sut);
  // As in fig11b: the mobile robot's new place in parallel to arm_at_handover is made by a transition that
  // waits for place:arm_at_handover, and the arm's half of the hand-over waits for that new place.
  const net::Net& arm = sut.parts[0];
  const net::Net& mobile = sut.parts[1];
  const net::Transition* offer = transition(mobile, "handover/offer_mobile");
  ASSERT_NE(offer, nullptr);
  EXPECT_TRUE(has_gate(offer->permissive, "place:arm_at_handover"));
  ASSERT_EQ(offer->outputs.size(), 1U);
  const std::string ready = offer->outputs[0].place;
  const net::Transition* commit = transition(arm, "handover");
  ASSERT_NE(commit, nullptr);
  EXPECT_TRUE(has_gate(commit->permissive, "place:" + ready));
  EXPECT_EQ(commit->inputs.size(), 1U);
  EXPECT_EQ(commit->inputs[0].place, "arm_at_handover");
  const net::Transition* take = transition(mobile, "handover/take_mobile");
  ASSERT_NE(take, nullptr);
  EXPECT_TRUE(std::any_of(take->outputs.begin(), take->outputs.end(), [](const net::Arc& a) { return a.place == "mobile_carry"; }));
  // The arm's part mirrors the mobile's ready place so that it checks on its own.
  const net::Place* mirror = arm.find_place(ready);
  ASSERT_NE(mirror, nullptr);
  EXPECT_TRUE(is_mirror(*mirror, "arm"));

  const auto report = equivalence(original, composed(sut, "fig11a"));
  ASSERT_TRUE(report.equivalent.has_value());
  EXPECT_TRUE(*report.equivalent) << to_text(report);
  EXPECT_GT(report.composed_states, report.quiescent_states);
  EXPECT_TRUE(report.missing_places.empty());
}

TEST(Decomposition, HandWrittenFig11bIsEquivalentToFig11aOnTheirCommonPlaces) {
  const auto report = equivalence(load("nets/fig11a_shared_transition.yaml"), load("nets/fig11b_decomposed.yaml"));
  EXPECT_EQ(report.missing_places, (std::vector<std::string>{"mobile_idle"}));
  EXPECT_EQ(report.auxiliary, (std::vector<std::string>{"mobile_ready_to_take"}));
  ASSERT_TRUE(report.equivalent.has_value());
  EXPECT_TRUE(*report.equivalent) << to_text(report);
}

TEST(Decomposition, CarryingNetSplitsIntoItsFourControllers) {
  const net::Net original = load("nets/carrying.yaml");
  const Decomposition sut = split(original);
  EXPECT_EQ(sut.controllers, (std::vector<std::string>{"arm", "mobile", "trajectory", "tracking"}));
  expect_local_arcs(sut);
  std::vector<std::string> shared;
  for (const auto& s : sut.shared) shared.push_back(s.transition);
  for (const char* t : {"task_start", "start_loading", "end_loading", "to_station/lock_subgoal_r", "to_station/map_lock"}) {
    EXPECT_NE(std::find(shared.begin(), shared.end(), t), shared.end()) << t;
  }
  // Obstacle avoidance (mobile) reads the tracking controller's place through a gate: a message to carry.
  EXPECT_TRUE(std::any_of(sut.gates.begin(), sut.gates.end(), [](const GateLink& g) {
    return g.gate == "place:to_station/track_subgoal" && g.from == "tracking" && g.to == "mobile";
  }));
}

/// The carrying net with the trajectory and tracking controllers inside the mobile robot's part and without
/// its fault handling (slips, the lost radio link): a composition the full search still covers.
/// The carrying net without its fault branches, with the controllers named in `into` renamed.
net::Net carrying_without_faults(const std::map<std::string, std::string>& into) {
  net::Net original = load("nets/carrying.yaml");
  const std::set<std::string> faults = {"reidentify",       "loading_cancelled", "mobile_halted",
                                        "slipped_in_grasp", "part_reidentified", "none_after_loss",
                                        "mobile_released",  "slipped_in_loading", "link_lost_to_depository",
                                        "mobile_resumed"};
  std::erase_if(original.places, [&](const auto& p) { return faults.count(p.id) != 0; });
  std::erase_if(original.transitions, [&](const auto& t) { return faults.count(t.id) != 0; });
  const auto rename = [&](std::string& controller) {
    if (const auto it = into.find(controller); it != into.end()) controller = it->second;
  };
  for (auto& p : original.places) rename(p.controller);
  for (auto& t : original.transitions) rename(t.controller);
  return original;
}

net::Net carrying_of_two_robots() { return carrying_without_faults({{"trajectory", "mobile"}, {"tracking", "mobile"}}); }

TEST(Decomposition, CarryingNetSplitBetweenTheArmAndTheMobileRobotIsEquivalent) {
  const net::Net original = carrying_of_two_robots();
  const Decomposition sut = split(original);
  EXPECT_EQ(sut.controllers, (std::vector<std::string>{"arm", "mobile"}));
  expect_local_arcs(sut);
  const auto report = equivalence(original, composed(sut, "carrying"));
  ASSERT_TRUE(report.equivalent.has_value());
  EXPECT_TRUE(*report.equivalent) << to_text(report);
  // 88 since Movement to station reports its goal only with its map loop at rest (a proper refinement, issue 13
  // item 5); 128 before, with the map loop's last step interleaved after the exit.
  EXPECT_EQ(report.original_states, 88U);
  EXPECT_EQ(report.quiescent_states, 88U);
}

TEST(Decomposition, AFollowerWithdrawsWhenAPlaceGateOfTheCommitTurnsAgainstIt) {
  // B offers r to t while g is marked; then B's own `leave` takes g, so A can no longer commit while a stays
  // marked. Before the gated withdrawal B held r for ever (the four-controller carrying net's map_lock
  // deadlocked the same way, with track_subgoal as the gate).
  const net::Net original = test::net_from_text(R"(net: gated
places:
  - {id: a, tokens: 1, controller: A}
  - {id: a_done, controller: A}
  - {id: r, tokens: 1, controller: B}
  - {id: g, tokens: 1, controller: B}
  - {id: h, controller: B}
  - {id: done, controller: B}
transitions:
  - {id: t, in: [a, r], out: [a_done], permissive: ["place:g"]}
  - {id: leave, in: [g], out: [h]}
  - {id: use, in: [r, h], out: [done]}
)");
  const Decomposition sut = split(original);
  ASSERT_EQ(sut.shared.size(), 1U);
  const net::Net& b = sut.parts[1];
  const net::Transition* offer = transition(b, "t/offer_B");
  ASSERT_NE(offer, nullptr);
  EXPECT_TRUE(has_gate(offer->permissive, "place:g"));
  const net::Transition* withdraw = transition(b, "t/withdraw_B_1");
  ASSERT_NE(withdraw, nullptr);
  EXPECT_TRUE(has_gate(withdraw->inhibitive, "place:g"));
  EXPECT_TRUE(has_gate(withdraw->inhibitive, "place:t/committed"));
  const auto report = equivalence(original, composed(sut, "gated"));
  ASSERT_TRUE(report.equivalent.has_value());
  EXPECT_TRUE(*report.equivalent) << to_text(report);
  EXPECT_EQ(report.stuck_count, 0U);
  EXPECT_EQ(report.original_states, 5U);
}

/// The reduced and the full search of one composition give the same answer and the same markings.
void expect_reduced_agrees(const net::Net& original, const net::Net& composition) {
  EquivalenceOptions options;
  options.max_states = 5'000'000;
  options.reduced = false;
  const auto full = check_equivalence(*compile(original), *compile(composition), options);
  options.reduced = true;
  const auto reduced = check_equivalence(*compile(original), *compile(composition), options);
  ASSERT_TRUE(full.equivalent.has_value());
  ASSERT_TRUE(reduced.equivalent.has_value());
  EXPECT_EQ(*reduced.equivalent, *full.equivalent) << to_text(full) << to_text(reduced);
  EXPECT_EQ(reduced.quiescent_states, full.quiescent_states);
  EXPECT_EQ(reduced.missing_count, full.missing_count);
  EXPECT_EQ(reduced.extra_count, full.extra_count);
  EXPECT_EQ(reduced.stuck_count == 0, full.stuck_count == 0);
  EXPECT_LE(reduced.composed_states, full.composed_states);
  std::cout << composition.name << ": " << full.composed_states << " states in full, " << reduced.composed_states
            << " reduced\n";
}

TEST(Decomposition, TheReducedSearchAgreesWithTheFullOne) {
  // Three controllers (the trajectory and tracking ones as one): 192,456 composed markings in full.
  net::Net three = carrying_without_faults({{"tracking", "trajectory"}});
  three.name = "carrying_of_three_controllers";
  for (const auto& original : {load("nets/fig11a_shared_transition.yaml"), carrying_of_two_robots(), three,
                               test::net_from_text(test::RACY_SHARED_TRANSITION)}) {
    SCOPED_TRACE(original.name);
    expect_reduced_agrees(original, composed(split(original), original.name));
  }
  // A broken handshake (its take loses the follower's output): markings the original never reaches.
  const net::Net fig11a = load("nets/fig11a_shared_transition.yaml");
  Decomposition lossy = split(fig11a);
  for (auto& t : lossy.parts[1].transitions) {
    if (t.id == "handover/take_mobile") std::erase_if(t.outputs, [](const net::Arc& a) { return a.place == "mobile_carry"; });
  }
  expect_reduced_agrees(fig11a, composed(lossy, "lossy"));
  // A handshake that can go round for ever (offer, withdraw, offer ...) while a local step `leave` makes it
  // unable to finish: a search that kept to the handshake's loop would never see the stuck markings.
  const net::Net local = test::net_from_text(R"(net: local
places:
  - {id: here, tokens: 1}
  - {id: gone}
transitions:
  - {id: leave, in: [here], out: [gone]}
)");
  const net::Net looping = test::net_from_text(R"(net: looping
places:
  - {id: here, tokens: 1}
  - {id: gone}
  - {id: offered, tokens: 1}
  - {id: withdrawn}
transitions:
  - {id: leave, in: [here], out: [gone]}
  - {id: withdraw, in: [offered], out: [withdrawn]}
  - {id: offer, in: [withdrawn], out: [offered]}
  - {id: finish, in: [withdrawn], permissive: ["place:here"]}
)");
  expect_reduced_agrees(local, looping);
}

TEST(Decomposition, TheCarryingNetSplitIntoItsFourControllersIsEquivalent) {
  // Issue 18 item 7: the full space passes 17 million markings; the reduced one is small.
  const net::Net original = load("nets/carrying.yaml");
  const Decomposition sut = split(original);
  EXPECT_EQ(sut.controllers, (std::vector<std::string>{"arm", "mobile", "trajectory", "tracking"}));
  const auto report = equivalence(original, composed(sut, "carrying"));
  ASSERT_TRUE(report.equivalent.has_value()) << to_text(report);
  EXPECT_TRUE(*report.equivalent) << to_text(report);
  EXPECT_TRUE(report.reduced);
  EXPECT_FALSE(report.partial);
  EXPECT_EQ(report.original_states, 282U);
  EXPECT_EQ(report.quiescent_states, 282U);
  std::cout << "four controllers: " << report.composed_states << " markings stored\n";
}

TEST(Decomposition, TheReducedSearchFindsTheDeadlockOfTheFourControllerSplitWithoutTheGatedWithdrawal) {
  // The split as it was before the gated withdrawal: tracking offers `location_free` to `map_lock` whatever
  // `track_subgoal` holds and cannot take the offer back when `track_subgoal` goes out. The full search found
  // that dead marking after 729,550 markings; the reduced one must find it too.
  const net::Net original = load("nets/carrying.yaml");
  Decomposition before = split(original);
  ASSERT_EQ(before.controllers[3], "tracking");
  net::Net& tracking = before.parts[3];
  ASSERT_EQ(std::erase_if(tracking.transitions,
                          [](const net::Transition& t) { return t.id == "to_station/map_lock/withdraw_tracking_1"; }),
            1U);
  for (auto& t : tracking.transitions) {
    if (t.id != "to_station/map_lock/offer_tracking") continue;
    ASSERT_EQ(std::erase_if(t.permissive, [](const net::GateRef& g) { return g.text == "place:to_station/track_subgoal"; }),
              1U);
  }
  const auto report = equivalence(original, composed(before, "carrying"));
  ASSERT_TRUE(report.equivalent.has_value()) << to_text(report);
  EXPECT_FALSE(*report.equivalent);
  EXPECT_GT(report.stuck_count, 0U);
  ASSERT_FALSE(report.stuck.empty());
  EXPECT_EQ(report.stuck[0].marking.count("to_station/map_lock/ready_tracking"), 1U) << to_text(report);
}

TEST(Decomposition, ACheckStoppedByALimitIsPartialWithItsReasonAndNoAnswer) {
  const net::Net original = load("nets/fig11a_shared_transition.yaml");
  const auto composition = compile(composed(split(original), "fig11a"));
  const auto check = [&](const EquivalenceOptions& options, StopReason reason) {
    const auto report = check_equivalence(*compile(original), *composition, options);
    EXPECT_TRUE(report.partial);
    EXPECT_EQ(report.partial_reason, reason);
    EXPECT_FALSE(report.equivalent.has_value()) << to_text(report);
    EXPECT_NE(to_json(report).find(std::string("\"partial_reason\":\"") + to_string(reason) + "\""),
              std::string::npos)
        << to_json(report);
  };
  EquivalenceOptions options;
  options.max_states = 10;  // the original has 8 markings: the composition's search is the one stopped
  check(options, StopReason::MAX_STATES);
  options = {};
  options.deadline = std::chrono::steady_clock::now();
  check(options, StopReason::TIME_LIMIT);
  options = {};
  const std::atomic<bool> interrupted{true};
  options.interrupt = &interrupted;
  check(options, StopReason::INTERRUPTED);
  options = {};
  options.max_memory = 1;
  check(options, StopReason::MAX_MEMORY);
}

TEST(Decomposition, ACompositionThatCanGetStuckIsReportedNotEquivalent) {
  const net::Net original = test::net_from_text(test::RACY_SHARED_TRANSITION);
  const auto report = equivalence(original, composed(split(original), "racy"));
  ASSERT_TRUE(report.equivalent.has_value());
  EXPECT_FALSE(*report.equivalent);
  EXPECT_GT(report.stuck_count, 0U) << to_text(report);
  ASSERT_FALSE(report.stuck.empty());
  EXPECT_EQ(report.stuck[0].marking.count("x"), 1U) << to_text(report);
}

TEST(Decomposition, AHandshakeThatLosesTheFollowersOutputReachesMarkingsTheOriginalNeverDoes) {
  // The generated split of fig11a, broken by hand: the mobile robot's take no longer marks mobile_carry,
  // so after a hand-over the mobile robot is neither idle nor carrying.
  const net::Net original = load("nets/fig11a_shared_transition.yaml");
  Decomposition d = split(original);
  for (auto& t : d.parts[1].transitions) {
    if (t.id != "handover/take_mobile") continue;
    std::erase_if(t.outputs, [](const net::Arc& a) { return a.place == "mobile_carry"; });
  }
  const auto report = equivalence(original, composed(d, "lossy"));
  ASSERT_TRUE(report.equivalent.has_value());
  EXPECT_FALSE(*report.equivalent) << to_text(report);
  EXPECT_GT(report.extra_count, 0U) << to_text(report);
  ASSERT_FALSE(report.extra.empty());
  EXPECT_EQ(report.extra[0].marking.count("mobile_idle"), 0U);
  EXPECT_EQ(report.extra[0].marking.count("mobile_carry"), 0U);
}

TEST(Decomposition, APlaceWithoutControllerIsRefusedWithItsLine) {
  const net::Net net = test::net_from_text(R"(net: untagged
places:
  - {id: a, tokens: 1, controller: A}
  - b
transitions:
  - {id: t, in: [a], out: [b]}
)");
  const auto sut = decompose(net);
  EXPECT_FALSE(sut.ok());
  ASSERT_EQ(sut.diagnostics.items().size(), 1U);
  EXPECT_EQ(base::format(sut.diagnostics.items()[0]), "inline.yaml:4:5: place 'b' has no controller; tag it (controller: NAME) to split the net");
}

TEST(Decomposition, TwoPartsDefiningOnePlaceAreRefused) {
  Decomposition d = split(load("nets/fig11a_shared_transition.yaml"));
  d.parts[1].places.push_back(d.parts[0].places[0]);
  d.parts[1].places.back().controller = "mobile";
  base::Diagnostics diagnostics;
  EXPECT_FALSE(compose(d.parts, d.controllers, "twice", diagnostics).has_value());
  EXPECT_NE(diagnostics.to_string().find("place 'arm_idle' is defined by two parts"), std::string::npos)
      << diagnostics.to_string();
}

}  // namespace
}  // namespace cellnet::analysis
