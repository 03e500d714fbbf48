// SPDX-License-Identifier: Apache-2.0
// What the paper's text says of its nets, proved on their whole state spaces (every gate free): Fig. 4(a)'s first
// transition never fires again before its last, Fig. 5's dummy places bound each motion unit's work, and Fig. 8's
// two representations are equivalent on the places they share.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "test_paths.hpp"

namespace cellnet::analysis {
namespace {

std::shared_ptr<const net::CompiledNet> load(const std::string& relative) {
  auto result = net::load_net(test::source_path(relative));
  if (!result.ok()) {
    ADD_FAILURE() << relative << ":\n" << result.diagnostics.to_string();
    return nullptr;
  }
  return net::compile(*result.net);
}

std::uint32_t sum(const net::CompiledNet& net, const std::vector<std::uint32_t>& marking,
                  const std::vector<std::string>& places) {
  std::uint32_t total = 0;
  for (const auto& id : places) {
    const auto it = std::find(net.place_ids.begin(), net.place_ids.end(), id);
    EXPECT_NE(it, net.place_ids.end()) << id;
    if (it != net.place_ids.end()) total += marking[static_cast<std::size_t>(it - net.place_ids.begin())];
  }
  return total;
}

/// Every reachable marking of `file` (gates free) holds exactly one token on `places` together.
void expect_one_token_on(const std::string& file, const std::vector<std::string>& places) {
  SCOPED_TRACE(file);
  const auto net = load(file);
  ASSERT_NE(net, nullptr);
  const auto space = StateSpace::explore(*net, ExploreOptions{});
  ASSERT_FALSE(space.partial());
  ASSERT_GT(space.state_count(), 1U);
  std::vector<std::uint32_t> marking;
  for (StateId s = 0; s < space.state_count(); ++s) {
    space.marking(s, marking);
    ASSERT_EQ(sum(*net, marking, places), 1U) << "state " << s;
  }
}

TEST(PaperNetProperties, Fig04aFirstTransitionFiresAgainOnlyAfterTheLast) {
  // One token on the robot's cycle: `pick` takes it from robot_waiting, only `place` gives it back.
  expect_one_token_on("nets/fig04a_pick_and_place.yaml", {"robot_waiting", "approach", "grasp", "carry", "release"});
  // And 4(b)'s dummy place says exactly that the robot is operating.
  expect_one_token_on("nets/fig04b_pick_and_place_robot.yaml", {"robot_waiting", "robot"});
}

TEST(PaperNetProperties, Fig05EachMotionUnitsDummyPlaceBoundsItsWorkToOnePart) {
  expect_one_token_on("nets/fig05_two_motion_units.yaml", {"unit1_free", "unit1_reach", "unit1_transfer"});
  expect_one_token_on("nets/fig05_two_motion_units.yaml", {"unit2_free", "unit2_insert", "unit2_fasten"});
  // The units do work on two parts at once: some reachable marking has both busy.
  const auto net = load("nets/fig05_two_motion_units.yaml");
  ASSERT_NE(net, nullptr);
  const auto space = StateSpace::explore(*net, ExploreOptions{});
  bool both = false;
  std::vector<std::uint32_t> marking;
  for (StateId s = 0; s < space.state_count(); ++s) {
    space.marking(s, marking);
    both = both || (sum(*net, marking, {"unit1_reach", "unit1_transfer"}) == 1 &&
                    sum(*net, marking, {"unit2_insert", "unit2_fasten"}) == 1);
  }
  EXPECT_TRUE(both);
}

/// The reachable markings of a net projected on `places`, and the steps between two different projections.
struct Projection {
  std::set<std::vector<std::uint32_t>> markings;
  std::set<std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>>> steps;
};

Projection project(const net::CompiledNet& net, const std::vector<std::string>& places) {
  Projection out;
  ExploreOptions options;
  options.keep_graph = true;
  const auto space = StateSpace::explore(net, options);
  EXPECT_FALSE(space.partial()) << net.file;
  std::vector<std::size_t> index;
  for (const auto& id : places) {
    const auto it = std::find(net.place_ids.begin(), net.place_ids.end(), id);
    EXPECT_NE(it, net.place_ids.end()) << net.file << " has no place " << id;
    index.push_back(it == net.place_ids.end() ? 0 : static_cast<std::size_t>(it - net.place_ids.begin()));
  }
  auto projected = [&](StateId s) {
    std::vector<std::uint32_t> marking;
    space.marking(s, marking);
    std::vector<std::uint32_t> p;
    for (const std::size_t i : index) p.push_back(marking[i]);
    return p;
  };
  for (StateId s = 0; s < space.state_count(); ++s) {
    const auto from = projected(s);
    out.markings.insert(from);
    for (std::uint64_t e = space.edge_begin(s); e < space.edge_begin(s + 1); ++e) {
      const auto to = projected(space.edge_target(e));
      if (to != from) out.steps.emplace(from, to);
    }
  }
  return out;
}

Projection project(const std::string& file, const std::vector<std::string>& places) {
  const auto net = load(file);
  return net == nullptr ? Projection{} : project(*net, places);
}

const std::vector<std::string> FIG08_SHARED = {"r1_fetch", "r1_hold", "r1_put_down",
                                               "r2_fetch", "r2_attach", "r2_retract"};

TEST(PaperNetProperties, Fig08CyclicAndParallelFormsAreEquivalentOnTheActionPlaces) {
  // The sense the nets' headers state: the same reachable markings and the same steps, projected on the six
  // places the two representations share (what the robots do).
  const Projection cyclic = project("nets/fig08a_cooperation_cyclic.yaml", FIG08_SHARED);
  const Projection parallel = project("nets/fig08b_cooperation_parallel.yaml", FIG08_SHARED);
  EXPECT_GE(cyclic.markings.size(), 6U);  // idle, both fetching, ..., one robot back before the other
  EXPECT_EQ(cyclic.markings, parallel.markings);
  EXPECT_EQ(cyclic.steps, parallel.steps);
}

TEST(PaperNetProperties, Fig08FormsThatLetOneRobotStartAloneAreNotEquivalent) {
  // The check can fail: a cyclic form whose robots start their cycles on their own reaches markings the
  // parallel form does not (robot 1 fetching again while robot 2 still retracts).
  const std::string file = test::write_file(test::scratch_dir(), "fig08a_own_starts.yaml", R"(net: own_starts
places:
  - {id: r1_idle, tokens: 1}
  - {id: r1_fetch, action: {device: arm1, command: FETCH}}
  - {id: r1_hold, action: {device: arm1, command: HOLD}}
  - {id: r1_put_down, action: {device: arm1, command: PUT_DOWN}}
  - {id: r2_idle, tokens: 1}
  - {id: r2_fetch, action: {device: arm2, command: FETCH}}
  - {id: r2_attach, action: {device: arm2, command: ATTACH}}
  - {id: r2_retract, action: {device: arm2, command: RETRACT}}
transitions:
  - {id: r1_start, in: [r1_idle], out: [r1_fetch]}
  - {id: r2_start, in: [r2_idle], out: [r2_fetch]}
  - {id: join_parts, in: [r1_fetch, r2_fetch], out: [r1_hold, r2_attach]}
  - {id: release_assembly, in: [r1_hold, r2_attach], out: [r1_put_down, r2_retract]}
  - {id: r1_done, in: [r1_put_down], out: [r1_idle]}
  - {id: r2_done, in: [r2_retract], out: [r2_idle]}
)");
  auto result = net::load_net(file);
  ASSERT_TRUE(result.ok()) << result.diagnostics.to_string();
  const Projection own = project(*net::compile(*result.net), FIG08_SHARED);
  const Projection parallel = project("nets/fig08b_cooperation_parallel.yaml", FIG08_SHARED);
  EXPECT_NE(own.markings, parallel.markings);
  EXPECT_EQ(own.markings.count({1, 0, 0, 0, 0, 1}), 1U) << "robot 1 fetches while robot 2 retracts";
}

}  // namespace
}  // namespace cellnet::analysis
