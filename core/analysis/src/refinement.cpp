// SPDX-License-Identifier: Apache-2.0
// A macro place's subnet checked as a block on its own (paper section 4.1): one token at the entry always
// reaches the exit, safely, and taking the exit leaves the block as it was.
#include "cellnet/analysis/refinement.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/gate.hpp"
#include "cellnet/net/load.hpp"

namespace cellnet::analysis {
namespace {

using Marking = std::vector<std::uint32_t>;

/// Nested subnets deeper than this are left unchecked (load_net refuses them anyway).
constexpr int MAX_DEPTH = 32;

/// A subnet ready to explore: one token more in each entry place, and the marking its runs must end in.
struct Block {
  std::shared_ptr<const net::CompiledNet> compiled;
  Marking exit_marking;
  std::vector<net::PlaceId> entry;
  std::vector<net::PlaceId> exit;
  std::vector<std::uint32_t> limit;  ///< declared capacity per place (UNBOUNDED: none)
};

Block make_block(net::Net sub, net::Semantics semantics) {
  for (const auto& id : sub.interface->entry) {
    for (auto& p : sub.places) {
      if (p.id == id) ++p.tokens;
    }
  }
  Block b;
  b.compiled = net::compile(sub, semantics);
  const auto& c = *b.compiled;
  b.exit_marking = c.initial;
  for (const auto& id : sub.interface->entry) {
    const auto p = static_cast<net::PlaceId>(c.find_place(id));
    b.entry.push_back(p);
    --b.exit_marking[p];
  }
  for (const auto& id : sub.interface->exit) {
    const auto p = static_cast<net::PlaceId>(c.find_place(id));
    b.exit.push_back(p);
    ++b.exit_marking[p];
  }
  b.limit.resize(c.place_count());
  for (const auto& p : sub.places) b.limit[static_cast<std::size_t>(c.find_place(p.id))] = p.capacity;
  return b;
}

/// The fixed gates as the block names them: `done:M/x` of the expanded net is `done:x` of the subnet.
std::map<std::string, bool> block_gates(const std::map<std::string, bool>& fixed, const std::string& prefix,
                                        const net::CompiledNet& block) {
  std::map<std::string, bool> out;
  for (const auto& [name, value] : fixed) {
    std::string local = name;
    const auto gate = net::parse_gate(name);
    if (gate && gate->kind != net::GateKind::SIGNAL && gate->name.rfind(prefix, 0) == 0) {
      local = net::gate_prefix(gate->kind) + gate->name.substr(prefix.size());
    }
    if (block.find_signal(local) >= 0) out[local] = value;
  }
  return out;
}

/// Decides one block; fills the verdict, reason and witness of `check`.
class BlockJudge {
 public:
  BlockJudge(RefinementCheck& check, const Block& block, const std::string& prefix)
      : check_(check), block_(block), net_(*block.compiled), prefix_(prefix) {}

  void judge(const RefinementOptions& options, const std::map<std::string, bool>& gates) {
    ExploreOptions explore;
    explore.max_states = options.max_states;
    explore.keep_graph = true;
    explore.keep_parents = true;
    explore.fixed_gates = gates;
    space_ = StateSpace::explore(net_, explore);
    check_.states = space_.state_count();
    if (const auto& pump = space_.unbounded()) {
      fail("it is unbounded: repeating [ " + join(names(pump->pump)) + " ] adds tokens without end", pump->prefix);
      return;
    }
    if (space_.partial()) {
      check_.reason = "the block's search stopped after " + std::to_string(check_.states) + " states (--max-states)";
      return;
    }
    // A contact is the root of what else goes wrong (a token left beside the exit), so it is told first.
    if (!judge_contact_and_dead(options, gates)) return;
    if (!scan_markings()) return;
    if (!judge_exit_reached()) return;
    check_.proper = true;
  }

 private:
  /// Capacities, the exit marking's uniqueness, and which entry place stays marked; false once one fails.
  bool scan_markings() {
    std::vector<bool> always_marked(block_.entry.size(), true);
    Marking m;
    for (StateId s = 0; s < check_.states; ++s) {
      space_.marking(s, m);
      for (std::size_t p = 0; p < m.size(); ++p) {
        if (block_.limit[p] != net::UNBOUNDED && m[p] > std::max<std::uint32_t>(block_.limit[p], 1)) {
          fail("it is not safe: place '" + prefix_ + net_.place_ids[p] + "' holds " + std::to_string(m[p]) +
                   " tokens (capacity " + std::to_string(block_.limit[p]) + ")",
               space_.witness(s));
          return false;
        }
      }
      if (m == block_.exit_marking) exit_state_ = s;
      const bool at_exit = std::all_of(block_.exit.begin(), block_.exit.end(), [&](net::PlaceId p) { return m[p] > 0; });
      if (at_exit && m != block_.exit_marking) {
        fail("it reaches its exit with " + differences(m) + ", so taking the exit does not leave the block empty",
             space_.witness(s));
        return false;
      }
      for (std::size_t i = 0; i < block_.entry.size(); ++i) always_marked[i] = always_marked[i] && m[block_.entry[i]] > 0;
    }
    check_.holds_entry = std::find(always_marked.begin(), always_marked.end(), true) != always_marked.end();
    return true;
  }

  /// Under ce, a transition held back by a marked output; a transition that never fires.
  bool judge_contact_and_dead(const RefinementOptions& options, const std::map<std::string, bool>& gates) {
    AnalysisOptions asked;
    asked.questions = question::QUASI_LIVE | (net_.semantics == net::Semantics::CE ? question::CONTACT : 0U);
    asked.max_states = options.max_states;
    asked.fixed_gates = gates;
    asked.invariants = false;
    const AnalysisReport report = analyze(net_, asked);
    if (!report.contact.empty()) {
      const auto& c = report.contact.front();
      fail("it is not safe: '" + prefix_ + c.transition + "' would put a token into the marked place '" + prefix_ +
               c.full_places.front() + "' (a contact situation)",
           c.witness);
      return false;
    }
    if (report.dead_transitions && !report.dead_transitions->empty()) {
      fail("transition '" + prefix_ + report.dead_transitions->front() + "' never fires after the entry",
           std::vector<std::string>{});
      return false;
    }
    return true;
  }

  /// From every reachable marking the exit marking can be reached, and nothing fires there.
  bool judge_exit_reached() {
    std::vector<std::vector<StateId>> sources(check_.states);
    for (StateId s = 0; s < check_.states; ++s) {
      for (auto e = space_.edge_begin(s); e < space_.edge_begin(s + 1); ++e) sources[space_.edge_target(e)].push_back(s);
    }
    std::vector<bool> reaches(check_.states, false);
    std::deque<StateId> queue;
    if (exit_state_) {
      reaches[*exit_state_] = true;
      queue.push_back(*exit_state_);
    }
    while (!queue.empty()) {
      const StateId s = queue.front();
      queue.pop_front();
      for (const StateId from : sources[s]) {
        if (!reaches[from]) {
          reaches[from] = true;
          queue.push_back(from);
        }
      }
    }
    Marking m;
    for (StateId s = 0; s < check_.states; ++s) {
      if (reaches[s]) continue;
      space_.marking(s, m);
      const bool dead = space_.edge_begin(s) == space_.edge_begin(s + 1);
      fail(dead ? "it stops before its exit, at " + marked(m) + " no transition of the block can fire"
                : "it can run on from " + marked(m) + " without ever reaching its exit",
           space_.witness(s));
      return false;
    }
    const StateId at_exit = *exit_state_;
    if (space_.edge_begin(at_exit) != space_.edge_begin(at_exit + 1)) {
      std::vector<net::TransitionId> sequence = space_.witness(at_exit);
      sequence.push_back(space_.edge_transition(space_.edge_begin(at_exit)));
      fail("it goes on after reaching its exit: '" + prefix_ + net_.transition_ids[sequence.back()] +
               "' can fire there",
           sequence);
      return false;
    }
    return true;
  }

  void fail(std::string reason, const std::vector<net::TransitionId>& sequence) {
    fail(std::move(reason), names(sequence));
  }
  void fail(std::string reason, const std::vector<std::string>& sequence) {
    check_.proper = false;
    check_.reason = std::move(reason);
    check_.witness.clear();
    for (const auto& t : sequence) check_.witness.push_back(prefix_ + t);
  }

  [[nodiscard]] std::vector<std::string> names(const std::vector<net::TransitionId>& sequence) const {
    std::vector<std::string> out;
    for (const auto t : sequence) out.push_back(net_.transition_ids[t]);
    return out;
  }

  static std::string join(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : " ") + w;
    return out;
  }

  /// "{ a b }": the marked places of a marking.
  [[nodiscard]] std::string marked(const Marking& m) const {
    std::string out = "{";
    for (std::size_t p = 0; p < m.size(); ++p) {
      if (m[p] > 0) out += " " + prefix_ + net_.place_ids[p];
    }
    return out + " }";
  }

  /// "'a', 'b' still marked": where a marking holds more than the exit marking.
  [[nodiscard]] std::string differences(const Marking& m) const {
    std::string out;
    for (std::size_t p = 0; p < m.size(); ++p) {
      if (m[p] != block_.exit_marking[p]) out += (out.empty() ? "'" : ", '") + prefix_ + net_.place_ids[p] + "'";
    }
    return out + " still marked";
  }

  RefinementCheck& check_;
  const Block& block_;
  const net::CompiledNet& net_;
  const std::string prefix_;
  StateSpace space_;
  std::optional<StateId> exit_state_;
};

void check_block(RefinementCheck& check, const net::Net& sub, const RefinementOptions& options) {
  const std::string prefix = check.macro + "/";
  const Block block = make_block(sub, options.semantics.value_or(sub.semantics));
  BlockJudge(check, block, prefix).judge(options, block_gates(options.fixed_gates, prefix, *block.compiled));
}

void collect(const net::Net& net, const std::string& prefix, const RefinementOptions& options,
             std::vector<RefinementCheck>& out, int depth) {
  for (const auto& place : net.places) {
    if (place.subnet.empty()) continue;
    RefinementCheck check;
    check.macro = prefix + place.id;
    check.subnet = place.subnet;
    check.where = place.where;
    const net::LoadResult loaded = net::load_net(place.subnet);
    if (!loaded.ok() || !loaded.net->interface) {
      check.proper = false;
      check.reason = loaded.diagnostics.ok() ? "the subnet has no `interface:`"
                                             : "the subnet does not load: " + loaded.diagnostics.items().front().message;
      out.push_back(std::move(check));
      continue;
    }
    check_block(check, *loaded.net, options);
    const std::string inner = check.macro + "/";
    out.push_back(std::move(check));
    const net::LoadResult raw = net::read_net_file(place.subnet);
    if (raw.net && depth < MAX_DEPTH) collect(*raw.net, inner, options, out, depth + 1);
  }
}

}  // namespace

std::vector<RefinementCheck> check_refinements(const net::Net& net, const RefinementOptions& options) {
  std::vector<RefinementCheck> out;
  collect(net, "", options, out, 0);
  return out;
}

bool all_proper(const std::vector<RefinementCheck>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const RefinementCheck& c) { return c.proper.value_or(false); });
}

std::string to_json(const std::vector<RefinementCheck>& checks) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& c : checks) {
    nlohmann::ordered_json j;
    j["subnet"] = c.subnet;
    j["line"] = c.where.line;
    j["proper"] = c.proper ? nlohmann::ordered_json(*c.proper) : nlohmann::ordered_json(nullptr);
    j["states"] = c.states;
    j["holds_entry"] = c.holds_entry;
    j["reason"] = c.reason;
    j["witness"] = c.witness;
    out[c.macro] = std::move(j);
  }
  return out.dump();
}

std::string describe(const RefinementCheck& check) {
  std::string out = "macro place '" + check.macro + "' (subnet " + check.subnet + ") ";
  out += check.proper ? "is no proper refinement: " : "could not be checked as a refinement: ";
  out += check.reason;
  if (!check.witness.empty()) {
    out += " (after [";
    for (const auto& t : check.witness) out += " " + t;
    out += " ])";
  }
  return out;
}

std::string to_text(const std::vector<RefinementCheck>& checks) {
  std::ostringstream out;
  for (const auto& c : checks) {
    if (c.proper.value_or(false)) {
      out << "  refinement " << c.macro << " (" << c.subnet << "): proper (" << c.states << " states)\n";
    } else {
      out << "  refinement " << c.macro << ": " << describe(c) << "\n";
    }
  }
  return out.str();
}

}  // namespace cellnet::analysis
