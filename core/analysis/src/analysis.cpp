// SPDX-License-Identifier: Apache-2.0
// Behavioural analysis on the reachability graph (issue 3). Gates are the environment: a transition whose
// marking condition holds may fire unless a gate fixed by --gates forbids it.
#include "cellnet/analysis/analysis.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>
#include <span>

#include "cellnet/analysis/deadlock_proof.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/analysis/structural.hpp"
#include "cellnet/analysis/stubborn_set.hpp"
#include "cellnet/net/derived_signal.hpp"
#include "cellnet/net/enabling.hpp"
#include "scc.hpp"

namespace cellnet::analysis {
namespace {

constexpr std::size_t MAX_LISTED = 10;

/// The outputs of t without room for what it adds, when eq. 1's other clauses that a marking decides hold (its
/// signal gates are the environment's); nullopt when one of those refuses.
std::optional<std::vector<net::PlaceId>> full_outputs(const net::CompiledNet& net, net::TransitionId t,
                                                      const std::vector<std::uint32_t>& m) {
  const net::TransitionArcs arcs = net::arcs_of(net, t);
  std::vector<net::PlaceId> full;
  bool refused_otherwise = false;
  net::each_refusal(arcs, m, net.capacity, net::FreeSignals{}, [&](net::Clause clause, std::uint32_t i) {
    if (clause != net::Clause::OUTPUT_FULL) {
      refused_otherwise = true;
      return false;
    }
    full.push_back(arcs.outputs[i].place);
    return true;
  });
  if (refused_otherwise) return std::nullopt;
  return full;
}

std::vector<std::string> names(const std::vector<std::string>& ids, const std::vector<net::TransitionId>& seq) {
  std::vector<std::string> out;
  out.reserve(seq.size());
  for (auto t : seq) out.push_back(ids[t]);
  return out;
}

}  // namespace

std::uint32_t parse_question(const std::string& name) {
  static const std::map<std::string, std::uint32_t> bits = {
      {"deadlock", question::DEADLOCK},       {"safe", question::SAFE},
      {"live", question::LIVE},               {"quasi-live", question::QUASI_LIVE},
      {"reversible", question::REVERSIBLE},   {"stable-marking", question::STABLE},
      {"contact", question::CONTACT},         {"conflicts", question::CONFLICTS},
      {"properties", question::PROPERTIES},   {"invariants", question::STRUCTURE}};
  const auto it = bits.find(name);
  return it == bits.end() ? 0 : it->second;
}

const std::vector<std::string>& question_names() {
  static const std::vector<std::string> names = {"deadlock", "safe",     "live",      "quasi-live", "reversible",
                                                 "stable-marking", "contact", "conflicts", "properties", "invariants"};
  return names;
}

namespace {

/// Questions whose answer needs a state search.
constexpr std::uint32_t SEARCHED = question::ALL & ~question::STRUCTURE;
/// Questions that show a witness (the breadth-first tree is kept for them).
constexpr std::uint32_t WITNESSED = question::DEADLOCK | question::CONTACT | question::CONFLICTS | question::PROPERTIES;

/// What the search has found so far, one expanded state at a time (so it can stop as soon as every question
/// asked is decided). Rebuilt when the explorer starts over with token counts.
class Findings {
 public:
  Findings(const net::CompiledNet& net, const AnalysisOptions& options, AnalysisReport& r)
      : net_(net), options_(options), r_(r), np_(net.place_count()), nt_(net.transition_count()) {
    r_.deadlock_count = 0;
    r_.deadlocks.clear();
    r_.contact_count = 0;
    r_.contact.clear();
    r_.conflicts.clear();
    r_.properties.clear();
    r_.bounds.clear();
    r_.max_tokens_per_marking = 0;
    max_tokens_.assign(np_, 0);
    min_tokens_.assign(np_, UINT32_MAX);
    fired_.assign(nt_, false);
    enabled_at_.assign(nt_, UINT32_MAX);
    conflict_of_.assign(np_, -1);
    stamp_.assign(np_, UINT64_MAX);
    first_enabled_.assign(np_, 0);
    if (asked(question::CONFLICTS)) {
      for (std::size_t p = 0; p < np_; ++p) {
        if (net.place_consumers[p].size() < 2) continue;
        conflict_of_[p] = static_cast<std::int64_t>(r_.conflicts.size());
        Conflict c;
        c.place = net.place_ids[p];
        for (auto t : net.place_consumers[p]) c.transitions.push_back(net.transition_ids[t]);
        r_.conflicts.push_back(std::move(c));
      }
    }
    unresolved_ = r_.conflicts.size();
    if (asked(question::PROPERTIES)) {
      for (const auto& p : options.properties) {
        r_.properties.push_back(PropertyResult{p.name, p.kind, std::nullopt, std::nullopt});
        uses_enabling_ = uses_enabling_ || net::uses_enabling(p.condition);
      }
    }
    undecided_properties_ = r_.properties.size();
    if (asked(question::PROPERTIES)) {
      for (const auto& b : options.bounds) {
        r_.bounds.push_back(BoundResult{b.name, std::nullopt, 0});
      }
    }
  }

  /// Takes in one expanded state; false when every question asked is decided.
  bool visit(const StateSpace& space, StateId s, std::span<const net::TransitionId> enabled) {
    space_ = &space;
    ++seen_;
    bool loaded = false;
    auto marking = [&]() -> const std::vector<std::uint32_t>& {
      if (!loaded) space.marking(s, m_);
      loaded = true;
      return m_;
    };
    for (const net::TransitionId t : enabled) {
      if (!fired_[t]) {
        fired_[t] = true;
        ++fired_count_;
      }
    }
    if (asked(question::SAFE | question::STABLE)) {
      const auto& m = marking();
      std::uint64_t sum = 0;
      for (std::size_t p = 0; p < np_; ++p) {
        max_tokens_[p] = std::max(max_tokens_[p], m[p]);
        min_tokens_[p] = std::min(min_tokens_[p], m[p]);
        sum += m[p];
        unsafe_ = unsafe_ || m[p] > 1;
      }
      r_.max_tokens_per_marking = static_cast<std::uint32_t>(std::max<std::uint64_t>(r_.max_tokens_per_marking, sum));
    }
    if (enabled.empty() && asked(question::DEADLOCK | question::LIVE)) dead(s, marking());
    if (ce() && asked(question::CONTACT)) contact(s, marking());
    if (unresolved_ > 0) conflicts(s, enabled, marking);
    if (undecided_properties_ > 0) properties(s, enabled, marking());
    if (!r_.bounds.empty()) bounds(marking());
    return !(targeted() && decided());
  }

  /// Fills the report from what was found; `whole`: every reachable state was expanded.
  void finish(bool whole) {
    for (auto& c : r_.conflicts) {
      if (!c.behavioural && whole) c.behavioural = false;
    }
    if (asked(question::SAFE)) {
      for (std::size_t p = 0; p < np_; ++p) r_.max_tokens_per_place[net_.place_ids[p]] = max_tokens_[p];
      if (unsafe_ || r_.unbounded) {
        r_.safe = false;
      } else if (whole) {
        r_.safe = true;
      }
    }
    if (asked(question::DEADLOCK)) {
      if (r_.deadlock_count > 0) {
        r_.deadlock = true;
      } else if (whole) {
        r_.deadlock = false;
      }
    }
    if (asked(question::STABLE)) {
      const bool stable = stable_places() > 0;
      if (whole || !stable) r_.stable_marking = stable;
    }
    const bool all_fired = fired_count_ == nt_;
    if (asked(question::QUASI_LIVE) && (whole || all_fired)) {
      r_.quasi_live = all_fired;
      std::vector<std::string> dead;
      for (net::TransitionId t = 0; t < nt_; ++t) {
        if (!fired_[t]) dead.push_back(net_.transition_ids[t]);
      }
      r_.dead_transitions = std::move(dead);
    }
    if (asked(question::CONTACT) && ce()) {
      if (r_.contact_count > 0) {
        r_.contact_free = false;
      } else if (whole) {
        r_.contact_free = true;
      }
    } else if (asked(question::CONTACT)) {
      r_.contact_free = true;  // pt has no capacities to be full
    }
    for (auto& p : r_.properties) {
      if (!p.holds && whole) p.holds = p.kind != net::PropertyKind::REACHABLE;
    }
    for (auto& b : r_.bounds) {
      if (!b.value && whole) b.value = b.at_least;
    }
  }

  [[nodiscard]] bool all_fired() const { return fired_count_ == nt_; }

  /// The properties not decided yet, as goals of a reduction: the marking that decides each.
  std::span<const Goal> goals() {
    if (goals_for_ != undecided_properties_) {
      goals_.clear();
      for (std::size_t i = 0; i < r_.properties.size(); ++i) {
        if (r_.properties[i].holds) continue;
        goals_.push_back(Goal{&options_.properties[i].condition, r_.properties[i].kind == net::PropertyKind::ALWAYS});
      }
      goals_for_ = undecided_properties_;
    }
    return goals_;
  }

 private:
  [[nodiscard]] bool asked(std::uint32_t bits) const { return (options_.questions & bits) != 0; }
  [[nodiscard]] bool targeted() const { return options_.questions != question::ALL; }
  [[nodiscard]] bool ce() const { return net_.semantics == net::Semantics::CE; }

  [[nodiscard]] std::size_t stable_places() const {
    std::size_t n = 0;
    for (std::size_t p = 0; p < np_; ++p) n += seen_ > 0 && min_tokens_[p] == max_tokens_[p] ? 1 : 0;
    return n;
  }

  /// Whether every question asked has its answer (only a whole search decides the rest).
  [[nodiscard]] bool decided() const {
    if (asked(question::REVERSIBLE)) return false;  // needs the whole graph
    if (asked(question::LIVE) && !(r_.deadlock_count > 0 && nt_ > 0)) return false;  // a dead marking says "no"
    if (asked(question::DEADLOCK) && r_.deadlock_count == 0) return false;
    if (asked(question::SAFE) && !unsafe_) return false;
    if (asked(question::QUASI_LIVE) && fired_count_ < nt_) return false;
    if (asked(question::STABLE) && stable_places() > 0) return false;
    if (asked(question::CONTACT) && ce() && r_.contact_count == 0) return false;
    // A bound is known only once every marking was seen (nothing here caps a place's count).
    if (unresolved_ > 0 || undecided_properties_ > 0 || !r_.bounds.empty()) return false;
    return true;
  }

  WitnessedMarking witnessed(StateId s, const std::vector<std::uint32_t>& m) const {
    WitnessedMarking w;
    for (std::size_t p = 0; p < np_; ++p) {
      if (m[p] != 0) w.marking[net_.place_ids[p]] = m[p];
    }
    w.witness = names(net_.transition_ids, space_->witness(s));
    return w;
  }

  void dead(StateId s, const std::vector<std::uint32_t>& m) {
    ++r_.deadlock_count;
    if (r_.deadlocks.size() >= MAX_LISTED) return;
    Deadlock d;
    static_cast<WitnessedMarking&>(d) = witnessed(s, m);
    auto wait_on = [&](std::string what) {
      if (std::find(d.waits_on.begin(), d.waits_on.end(), what) == d.waits_on.end()) d.waits_on.push_back(what);
    };
    for (net::TransitionId t = 0; t < nt_; ++t) {
      const auto full = full_outputs(net_, t, m);
      if (!full) continue;
      for (const auto* gates : {&net_.permissive[t], &net_.inhibitive[t]}) {
        for (const auto& g : *gates) {
          if (g.kind == net::GateKind::PLACE) continue;
          const std::string& name = net_.signals[g.index].name;
          const bool inhibitive = gates == &net_.inhibitive[t];
          auto it = options_.fixed_gates.find(name);
          if (it != options_.fixed_gates.end() && it->second == inhibitive) wait_on((inhibitive ? "!" : "") + name);
        }
      }
      if (ce()) {
        for (auto p : *full) wait_on("full:" + net_.place_ids[p]);
      }
    }
    r_.deadlocks.push_back(std::move(d));
  }

  void contact(StateId s, const std::vector<std::uint32_t>& m) {
    for (net::TransitionId t = 0; t < nt_; ++t) {
      if (space_->gate_blocked(t)) continue;
      const auto full = full_outputs(net_, t, m);
      if (!full || full->empty()) continue;
      ++r_.contact_count;
      if (r_.contact.size() < MAX_LISTED) {
        Contact c;
        static_cast<WitnessedMarking&>(c) = witnessed(s, m);
        c.transition = net_.transition_ids[t];
        for (auto p : *full) c.full_places.push_back(net_.place_ids[p]);
        r_.contact.push_back(std::move(c));
      }
    }
  }

  template <typename Marking>
  void conflicts(StateId s, std::span<const net::TransitionId> enabled, Marking& marking) {
    for (const net::TransitionId t : enabled) {
      for (const auto& a : net_.inputs[t]) {
        const std::int64_t ci = conflict_of_[a.place];
        if (ci < 0) continue;
        Conflict& c = r_.conflicts[static_cast<std::size_t>(ci)];
        if (c.behavioural) continue;
        if (stamp_[a.place] != s) {
          stamp_[a.place] = s;
          first_enabled_[a.place] = t;
        } else if (first_enabled_[a.place] != t) {
          c.behavioural = true;
          c.enabled_together = {net_.transition_ids[first_enabled_[a.place]], net_.transition_ids[t]};
          c.witness = witnessed(s, marking());
          --unresolved_;
        }
      }
    }
  }

  void properties(StateId s, std::span<const net::TransitionId> enabled, const std::vector<std::uint32_t>& m) {
    if (uses_enabling_) {
      for (const net::TransitionId t : enabled) enabled_at_[t] = s;
    }
    const auto is_enabled = [&](net::TransitionId t) { return enabled_at_[t] == s; };
    for (std::size_t i = 0; i < r_.properties.size(); ++i) {
      PropertyResult& p = r_.properties[i];
      if (p.holds) continue;
      const bool value = net::evaluate(options_.properties[i].condition, m.data(), is_enabled);
      // never: a marking where it holds breaks it; always: one where it does not; reachable: one where it does.
      const bool found = p.kind == net::PropertyKind::ALWAYS ? !value : value;
      if (!found) continue;
      p.holds = p.kind == net::PropertyKind::REACHABLE;
      p.witness = witnessed(s, m);
      --undecided_properties_;
    }
  }

  void bounds(const std::vector<std::uint32_t>& m) {
    for (std::size_t i = 0; i < r_.bounds.size(); ++i) {
      BoundResult& b = r_.bounds[i];
      const std::int64_t value = net::evaluate(options_.bounds[i].places, m.data());
      b.at_least = std::max(b.at_least, static_cast<std::uint64_t>(std::max<std::int64_t>(0, value)));
    }
  }

  const net::CompiledNet& net_;
  const AnalysisOptions& options_;
  AnalysisReport& r_;
  const std::size_t np_;
  const std::size_t nt_;
  const StateSpace* space_ = nullptr;
  std::vector<std::uint32_t> m_;
  std::uint64_t seen_ = 0;
  std::vector<std::uint32_t> max_tokens_;
  std::vector<std::uint32_t> min_tokens_;
  bool unsafe_ = false;
  std::vector<bool> fired_;
  std::size_t fired_count_ = 0;
  std::vector<std::uint32_t> enabled_at_;
  bool uses_enabling_ = false;
  std::size_t undecided_properties_ = 0;
  std::vector<Goal> goals_;
  std::size_t goals_for_ = SIZE_MAX;  // undecided_properties_ when goals_ was made
  std::vector<std::int64_t> conflict_of_;
  std::size_t unresolved_ = 0;
  std::vector<std::uint64_t> stamp_;
  std::vector<net::TransitionId> first_enabled_;
};

/// Whether the stubborn sets keep every answer asked: only deadlocks and properties (a bound, safeness or
/// liveness needs every marking), and a net the rules hold for.
bool partial_order_keeps_answers(const net::CompiledNet& net, const AnalysisOptions& options) {
  const std::uint32_t searched = options.questions & SEARCHED;
  return options.partial_order && (searched & ~(question::DEADLOCK | question::PROPERTIES)) == 0 &&
         options.bounds.empty() && StubbornSets::applies_to(net);
}

/// Whether the structural rules keep every answer asked: the deadlock question alone, on a net they hold for.
bool structural_keeps_answers(const net::CompiledNet& net, const AnalysisOptions& options) {
  return options.structural && options.questions == question::DEADLOCK && options.properties.empty() &&
         options.bounds.empty() && structural_reduction_applies(net);
}

/// The report of a net whose dead markings the structural proof ruled out: no state searched.
AnalysisReport proved_deadlock_free(const net::CompiledNet& net, const AnalysisOptions& options) {
  AnalysisReport r;
  r.net = net.name;
  r.semantics = net.semantics;
  r.questions = options.questions;
  r.deadlock = false;
  r.reductions = {"deadlock-proof"};
  return r;
}

/// The report of the reduced net read on the original: witnesses become firing sequences of the original.
void read_back(const ReducedNet& reduced, const std::string& name, AnalysisReport& r) {
  r.net = name;
  for (auto& d : r.deadlocks) d.witness = reduced.original_witness(d.witness);
  if (r.unbounded) {
    r.unbounded->prefix = reduced.original_witness(r.unbounded->prefix);
    r.unbounded->pump = reduced.original_witness(r.unbounded->pump);
  }
  for (auto& d : r.deadlocks) reduced.complete_marking(d.marking);
  for (auto& p : r.properties) {
    if (p.witness) reduced.complete_marking(p.witness->marking);
  }
  r.reductions.insert(r.reductions.begin(), "structural");
  r.removed = reduced.removed;
}

/// Whether removing implicit places keeps every answer asked: deadlocks and properties or bounds only (the
/// places they read are kept; safeness, bounds of every place, stable places, conflicts and invariants would
/// see the missing places), on a net the rules hold for.
bool implicit_places_keep_answers(const net::CompiledNet& net, const AnalysisOptions& options) {
  return options.structural && (options.questions & question::PROPERTIES) != 0 &&
         (options.questions & ~(question::DEADLOCK | question::PROPERTIES)) == 0 &&
         structural_reduction_applies(net);
}

/// Per place of `net`: whether a property or bound of `options` reads it.
std::vector<bool> places_read(const net::CompiledNet& net, const AnalysisOptions& options) {
  std::vector<bool> read(net.place_count(), false);
  const auto sum = [&](const net::TokenSum& s) {
    for (const auto& ref : s.places) read[ref.id] = true;
  };
  std::function<void(const net::Condition&)> walk = [&](const net::Condition& c) {
    sum(c.left);
    sum(c.right);
    for (const auto& operand : c.operands) walk(operand);
  };
  for (const auto& p : options.properties) walk(p.condition);
  for (const auto& b : options.bounds) sum(b.places);
  return read;
}

/// The properties and bounds of `options` bound again from `from`'s numbers to `to`'s (by id; every place and
/// transition they name is in both).
void rebind(AnalysisOptions& options, const net::CompiledNet& from, const net::CompiledNet& to) {
  const auto sum = [&](net::TokenSum& s) {
    for (auto& ref : s.places) ref.id = static_cast<std::uint32_t>(to.find_place(from.place_ids[ref.id]));
  };
  std::function<void(net::Condition&)> walk = [&](net::Condition& c) {
    sum(c.left);
    sum(c.right);
    for (auto& ref : c.transitions) {
      ref.id = static_cast<std::uint32_t>(to.find_transition(from.transition_ids[ref.id]));
    }
    for (auto& operand : c.operands) walk(operand);
  };
  for (auto& p : options.properties) walk(p.condition);
  for (auto& b : options.bounds) sum(b.places);
}

}  // namespace

AnalysisReport analyze(const net::CompiledNet& net, const AnalysisOptions& given) {
  if (structural_keeps_answers(net, given)) {
    if (deadlock_proof_applies(net) && proves_deadlock_free(net)) return proved_deadlock_free(net, given);
    if (const auto reduced = reduce_for_deadlocks(net)) {
      AnalysisOptions inner = given;
      inner.structural = false;
      AnalysisReport r = analyze(*reduced->net, inner);
      read_back(*reduced, net.name, r);
      return r;
    }
  }
  if (implicit_places_keep_answers(net, given)) {
    if (const auto reduced = reduce_implicit_places(net, places_read(net, given))) {
      AnalysisOptions inner = given;
      inner.structural = false;
      rebind(inner, net, *reduced->net);
      AnalysisReport r = analyze(*reduced->net, inner);
      read_back(*reduced, net.name, r);
      return r;
    }
  }
  // A derived signal whose inputs --gates fixes is fixed too; every other one is a free gate.
  AnalysisOptions options = given;
  options.fixed_gates = net::fix_derived(net, given.fixed_gates);
  AnalysisReport r;
  r.net = net.name;
  r.semantics = net.semantics;
  r.questions = options.questions;
  const std::size_t np = net.place_count();
  const std::size_t nt = net.transition_count();
  const std::uint32_t asked = options.questions;

  std::optional<Findings> findings;
  findings.emplace(net, options, r);
  if ((asked & SEARCHED) != 0) {
    ExploreOptions eo;
    eo.max_states = options.max_states;
    eo.max_memory = options.max_memory;
    eo.deadline = options.deadline;
    eo.interrupt = options.interrupt;
    eo.threads = options.threads;
    // Only liveness and reversibility need the arcs (for the strongly connected components).
    eo.keep_graph = (asked & (question::LIVE | question::REVERSIBLE)) != 0;
    eo.keep_parents = (asked & WITNESSED) != 0;
    eo.fixed_gates = options.fixed_gates;
    eo.progress = options.progress;
    eo.on_expanded = [&](const StateSpace& space, StateId s, std::span<const net::TransitionId> enabled) {
      return findings->visit(space, s, enabled);
    };
    eo.on_restart = [&] { findings.emplace(net, options, r); };
    std::optional<StubbornSets> stubborn;
    if (partial_order_keeps_answers(net, options)) {
      stubborn.emplace(net);
      r.reductions.push_back("stubborn-sets");
      const bool deadlocks = (asked & question::DEADLOCK) != 0;
      eo.reduce = [&, deadlocks](const std::uint32_t* m, std::span<const net::TransitionId> enabled,
                                 std::vector<char>& fire) { stubborn->choose(m, enabled, findings->goals(), deadlocks, fire); };
    }
    StateSpace space = StateSpace::explore(net, eo);
    if (stubborn && stubborn->given_up()) r.reductions.clear();  // it reduced too little to keep on
    r.states = space.state_count();
    r.edges = space.edge_count();
    r.partial = space.partial();
    r.partial_reason = space.unbounded() ? StopReason::UNBOUNDED : space.stop_reason();
    r.store_bytes = space.store_bytes();
    if (const auto& u = space.unbounded()) {
      Unboundedness ub;
      for (auto p : u->places) ub.places.push_back(net.place_ids[p]);
      ub.prefix = names(net.transition_ids, u->prefix);
      ub.pump = names(net.transition_ids, u->pump);
      r.unbounded = std::move(ub);
    }
    const bool whole = !r.partial;
    findings->finish(whole);
    const auto n = static_cast<StateId>(r.states);
    if (whole && eo.keep_graph) {
      auto comps = detail::strongly_connected(
          n, [&](StateId v) { return space.edge_begin(v + 1) - space.edge_begin(v); },
          [&](StateId v, std::uint64_t i) { return space.edge_target(space.edge_begin(v) + i); });
      if ((asked & question::REVERSIBLE) != 0) r.reversible = comps.count() == 1;
      bool live = findings->all_fired();
      std::vector<std::uint32_t> seen(nt, UINT32_MAX);
      for (std::size_t c = 0; c < comps.count() && live; ++c) {
        bool terminal = true;
        std::size_t distinct = 0;
        for (auto i = comps.begin[c]; i < comps.begin[c + 1] && terminal; ++i) {
          const StateId v = comps.members[i];
          for (auto e = space.edge_begin(v); e < space.edge_begin(v + 1); ++e) {
            if (comps.component[space.edge_target(e)] != c) {
              terminal = false;
              break;
            }
            const net::TransitionId t = space.edge_transition(e);
            if (seen[t] != c) {
              seen[t] = static_cast<std::uint32_t>(c);
              ++distinct;
            }
          }
        }
        if (terminal && distinct < nt) live = false;
      }
      if ((asked & question::LIVE) != 0) r.live = live;
    } else if ((asked & question::LIVE) != 0 && r.deadlock_count > 0 && nt > 0) {
      r.live = false;  // a dead marking is a terminal component without any transition
    }
  }
  if ((asked & question::STRUCTURE) == 0) return r;

  r.token_free_loops = token_free_loops(net);
  if (options.invariants) {
    r.p_invariants = p_invariants(net, options.max_invariants);
    r.t_invariants = t_invariants(net, options.max_invariants);
  }
  for (std::size_t p = 0; p < np; ++p) {
    if (!net.place_mutex[p]) continue;
    MutexProof proof;
    proof.place = net.place_ids[p];
    for (std::size_t i = 0; i < r.p_invariants.invariants.size() && !proof.proved; ++i) {
      const Invariant& inv = r.p_invariants.invariants[i];
      auto it = inv.weights.find(proof.place);
      if (it == inv.weights.end()) continue;
      // Two places a, b of the invariant can never be marked together when w_a + w_b exceeds its token sum.
      std::vector<std::string> excluded;
      bool all = true;
      for (const auto& [q, w] : inv.weights) {
        if (q == proof.place) continue;
        if (2 * w <= inv.tokens) all = false;
        excluded.push_back(q);
      }
      if (all && excluded.size() >= 2 && it->second + 0 > 0) {
        proof.proved = true;
        proof.excluded = std::move(excluded);
        proof.invariant = static_cast<std::int64_t>(i);
      }
    }
    r.mutex.push_back(std::move(proof));
  }
  return r;
}

}  // namespace cellnet::analysis
