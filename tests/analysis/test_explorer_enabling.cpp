// SPDX-License-Identifier: Apache-2.0
// The explorer's kernels (bit sets with their read-off groups, counts) enable exactly what the one rule of
// net/enabling.hpp enables, and so does the engine: on every reachable state of the paper nets and of the small
// MCC correctness models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "cellnet/engine/engine.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/enabling.hpp"
#include "cellnet/net/load.hpp"

namespace cellnet::analysis {
namespace {

constexpr std::uint64_t MAX_STATES = 20000;

std::vector<std::filesystem::path> paper_nets() {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(CELLNET_SOURCE_DIR) + "/nets")) {
    if (entry.path().extension() == ".yaml") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string mcc_dir() {
  if (const char* env = std::getenv("CELLNET_MCC_DIR")) return env;
  return std::string(CELLNET_SOURCE_DIR) + "/../shared/mcc";
}

/// The correctness-tier models of the MCC suite with at most `most` states (none when the suite is absent).
std::vector<std::string> small_mcc_models(std::uint64_t most) {
  std::vector<std::string> out;
  std::ifstream in(mcc_dir() + "/answers.tsv");
  std::string line;
  std::getline(in, line);  // header: model places transitions states ... tier
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string model, places, transitions, states;
    fields >> model >> places >> transitions >> states;
    if (line.find("correctness") != std::string::npos && std::stoull(states) <= most) out.push_back(model);
  }
  return out;
}

std::shared_ptr<const net::CompiledNet> load(const std::filesystem::path& path, net::Semantics semantics) {
  auto loaded = net::load_net(path.string());
  if (!loaded.ok()) return nullptr;
  return compile(*loaded.net, semantics);
}

/// Per expanded state whose arcs are all known, calls check(state, marking, fired) with the transitions that
/// have an arc out of it.
template <typename Check>
void each_explored_state(const StateSpace& space, Check&& check) {
  // A partial search's last expanded state may have lost arcs to the limit.
  const std::uint64_t complete = space.partial() ? space.expanded_count() - 1 : space.expanded_count();
  std::vector<std::uint32_t> marking;
  for (StateId s = 0; s < complete; ++s) {
    space.marking(s, marking);
    std::vector<net::TransitionId> fired;
    for (std::uint64_t e = space.edge_begin(s); e < space.edge_begin(s + 1); ++e) {
      fired.push_back(space.edge_transition(e));
    }
    std::sort(fired.begin(), fired.end());
    check(s, marking, fired);
  }
}

/// Checks that the explorer's arcs out of each state are those of the transitions the rule enables.
void expect_explorer_follows_the_rule(const net::CompiledNet& net, const std::string& what) {
  ExploreOptions options;
  options.keep_graph = true;
  options.max_states = MAX_STATES;
  const StateSpace space = StateSpace::explore(net, options);
  std::uint64_t mismatches = 0;
  each_explored_state(space, [&](StateId s, const std::vector<std::uint32_t>& m, const auto& fired) {
    std::vector<net::TransitionId> expected;
    for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
      if (!space.gate_blocked(t) && net::enabled(net::arcs_of(net, t), m, net.capacity, net::FreeSignals{})) {
        expected.push_back(t);
      }
    }
    if (expected != fired && mismatches++ < 3) {
      ADD_FAILURE() << what << ": state " << s << " (" << (space.bit_store() ? "bit" : "count")
                    << " store) fires " << fired.size() << " transitions, the rule enables " << expected.size();
    }
  });
}

TEST(ExplorerEnabling, ExplorerEnablesWhatTheRuleEnablesOnThePaperNets) {
  for (const auto& path : paper_nets()) {
    for (net::Semantics semantics : {net::Semantics::CE, net::Semantics::PT}) {
      const auto net = load(path, semantics);
      ASSERT_NE(net, nullptr) << path;
      expect_explorer_follows_the_rule(*net, path.filename().string() + " " + to_string(semantics));
    }
  }
}

TEST(ExplorerEnabling, ExplorerEnablesWhatTheRuleEnablesOnTheSmallMccModels) {
  const auto models = small_mcc_models(MAX_STATES);
  if (models.empty()) GTEST_SKIP() << "MCC suite not found at " << mcc_dir() << " (set CELLNET_MCC_DIR)";
  for (const auto& model : models) {
    const auto net = load(mcc_dir() + "/models/" + model + ".pnml", net::Semantics::PT);
    ASSERT_NE(net, nullptr) << model;
    expect_explorer_follows_the_rule(*net, model);
  }
}

/// With every signal fixed (alternately false and true, then the other way round), the engine enables in each
/// reachable marking exactly the transitions the explorer fires there.
TEST(ExplorerEnabling, EngineAndExplorerEnableTheSameTransitionsOnThePaperNets) {
  for (const auto& path : paper_nets()) {
    const auto net = load(path, net::Semantics::CE);
    ASSERT_NE(net, nullptr) << path;
    for (int phase = 0; phase < 2; ++phase) {
      ExploreOptions options;
      options.keep_graph = true;
      options.max_states = MAX_STATES;
      std::vector<std::uint8_t> values(net->signals.size());
      for (net::SignalId i = 0; i < values.size(); ++i) {
        values[i] = static_cast<std::uint8_t>((i + static_cast<net::SignalId>(phase)) % 2);
        options.fixed_gates[net->signals[i].name] = values[i] != 0;
      }
      const StateSpace space = StateSpace::explore(*net, options);
      engine::Engine sut(net);
      engine::EngineState state = sut.state();
      state.signals = values;
      each_explored_state(space, [&](StateId s, const std::vector<std::uint32_t>& m, const auto& fired) {
        state.tokens = m;
        sut.restore(state);
        std::vector<net::TransitionId> enabled;
        for (net::TransitionId t = 0; t < net->transition_count(); ++t) {
          if (sut.enabled(t)) enabled.push_back(t);
        }
        EXPECT_EQ(enabled, fired) << path.filename() << " phase " << phase << " state " << s;
      });
    }
  }
}

}  // namespace
}  // namespace cellnet::analysis
