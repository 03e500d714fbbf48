// Behavioural analysis on the reachability graph (issue 3). Gates are the environment: a transition whose
// marking condition holds may fire unless a gate fixed by --gates forbids it.
#include "cellnet/analysis/analysis.hpp"

#include <algorithm>
#include <optional>

#include "cellnet/analysis/state_space.hpp"
#include "cellnet/analysis/structural.hpp"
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

AnalysisReport analyze(const net::CompiledNet& net, const AnalysisOptions& options) {
  AnalysisReport r;
  r.net = net.name;
  r.semantics = net.semantics;
  const std::size_t np = net.place_count();
  const std::size_t nt = net.transition_count();

  ExploreOptions eo;
  eo.max_states = options.max_states;
  eo.threads = options.threads;
  eo.keep_graph = true;
  eo.keep_parents = true;
  eo.fixed_gates = options.fixed_gates;
  eo.progress = options.progress;
  StateSpace space = StateSpace::explore(net, eo);
  r.states = space.state_count();
  r.edges = space.edge_count();
  r.partial = space.partial();
  r.store_bytes = space.store_bytes();
  if (const auto& u = space.unbounded()) {
    Unboundedness ub;
    for (auto p : u->places) ub.places.push_back(net.place_ids[p]);
    ub.prefix = names(net.transition_ids, u->prefix);
    ub.pump = names(net.transition_ids, u->pump);
    r.unbounded = std::move(ub);
  }
  const bool whole = !r.partial;
  const auto n = static_cast<StateId>(r.states);
  const auto expanded = static_cast<StateId>(space.expanded_count());

  auto witnessed = [&](StateId s, const std::vector<std::uint32_t>& m) {
    WitnessedMarking w;
    for (std::size_t p = 0; p < np; ++p) {
      if (m[p] != 0) w.marking[net.place_ids[p]] = m[p];
    }
    w.witness = names(net.transition_ids, space.witness(s));
    return w;
  };

  // Token bounds and stable places.
  std::vector<std::uint32_t> max_tokens(np, 0);
  std::vector<std::uint32_t> min_tokens(np, UINT32_MAX);
  std::vector<std::uint32_t> m;
  const bool ce = net.semantics == net::Semantics::CE;
  // Structural conflicts: places with several consuming transitions.
  std::vector<std::int64_t> conflict_of(np, -1);
  for (std::size_t p = 0; p < np; ++p) {
    if (net.place_consumers[p].size() < 2) continue;
    conflict_of[p] = static_cast<std::int64_t>(r.conflicts.size());
    Conflict c;
    c.place = net.place_ids[p];
    for (auto t : net.place_consumers[p]) c.transitions.push_back(net.transition_ids[t]);
    r.conflicts.push_back(std::move(c));
  }
  std::size_t unresolved = r.conflicts.size();
  std::vector<std::uint64_t> stamp(np, UINT64_MAX);
  std::vector<net::TransitionId> first_enabled(np, 0);
  std::vector<bool> fired(nt, false);

  for (StateId s = 0; s < n; ++s) {
    space.marking(s, m);
    std::uint64_t sum = 0;
    for (std::size_t p = 0; p < np; ++p) {
      max_tokens[p] = std::max(max_tokens[p], m[p]);
      min_tokens[p] = std::min(min_tokens[p], m[p]);
      sum += m[p];
    }
    r.max_tokens_per_marking = static_cast<std::uint32_t>(std::max<std::uint64_t>(r.max_tokens_per_marking, sum));
    if (s >= expanded) continue;
    const std::uint64_t e0 = space.edge_begin(s);
    const std::uint64_t e1 = space.edge_begin(s + 1);
    for (std::uint64_t e = e0; e < e1; ++e) fired[space.edge_transition(e)] = true;
    if (e0 == e1 && (whole || s + 1 < expanded)) {
      ++r.deadlock_count;
      if (r.deadlocks.size() < MAX_LISTED) {
        Deadlock d;
        static_cast<WitnessedMarking&>(d) = witnessed(s, m);
        for (net::TransitionId t = 0; t < nt; ++t) {
          const auto full = full_outputs(net, t, m);
          if (!full) continue;
          for (const auto* gates : {&net.permissive[t], &net.inhibitive[t]}) {
            for (const auto& g : *gates) {
              if (g.kind == net::GateKind::PLACE) continue;
              const std::string& name = net.signals[g.index].name;
              const bool inhibitive = gates == &net.inhibitive[t];
              auto it = options.fixed_gates.find(name);
              if (it != options.fixed_gates.end() && it->second == inhibitive) {
                std::string what = (inhibitive ? "!" : "") + name;
                if (std::find(d.waits_on.begin(), d.waits_on.end(), what) == d.waits_on.end()) {
                  d.waits_on.push_back(what);
                }
              }
            }
          }
          if (ce) {
            for (auto p : *full) {
              std::string what = "full:" + net.place_ids[p];
              if (std::find(d.waits_on.begin(), d.waits_on.end(), what) == d.waits_on.end()) {
                d.waits_on.push_back(what);
              }
            }
          }
        }
        r.deadlocks.push_back(std::move(d));
      }
    }
    if (ce) {
      for (net::TransitionId t = 0; t < nt; ++t) {
        if (space.gate_blocked(t)) continue;
        const auto full = full_outputs(net, t, m);
        if (!full || full->empty()) continue;
        ++r.contact_count;
        if (r.contact.size() < MAX_LISTED) {
          Contact c;
          static_cast<WitnessedMarking&>(c) = witnessed(s, m);
          c.transition = net.transition_ids[t];
          for (auto p : *full) c.full_places.push_back(net.place_ids[p]);
          r.contact.push_back(std::move(c));
        }
      }
    }
    if (unresolved > 0) {
      for (std::uint64_t e = e0; e < e1; ++e) {
        const net::TransitionId t = space.edge_transition(e);
        for (const auto& a : net.inputs[t]) {
          const std::int64_t ci = conflict_of[a.place];
          if (ci < 0) continue;
          Conflict& c = r.conflicts[static_cast<std::size_t>(ci)];
          if (c.behavioural) continue;
          if (stamp[a.place] != s) {
            stamp[a.place] = s;
            first_enabled[a.place] = t;
          } else if (first_enabled[a.place] != t) {
            c.behavioural = true;
            c.enabled_together = {net.transition_ids[first_enabled[a.place]], net.transition_ids[t]};
            c.witness = witnessed(s, m);
            --unresolved;
          }
        }
      }
    }
  }
  for (auto& c : r.conflicts) {
    if (!c.behavioural && whole) c.behavioural = false;
  }
  for (std::size_t p = 0; p < np; ++p) r.max_tokens_per_place[net.place_ids[p]] = max_tokens[p];
  const bool unsafe = std::any_of(max_tokens.begin(), max_tokens.end(), [](std::uint32_t v) { return v > 1; });
  if (unsafe || r.unbounded) {
    r.safe = false;
  } else if (whole) {
    r.safe = true;
  }
  if (r.deadlock_count > 0) {
    r.deadlock = true;
  } else if (whole) {
    r.deadlock = false;
  }
  bool stable = false;
  for (std::size_t p = 0; p < np; ++p) stable = stable || (n > 0 && min_tokens[p] == max_tokens[p]);
  if (whole || !stable) r.stable_marking = stable;
  const bool all_fired = std::all_of(fired.begin(), fired.end(), [](bool f) { return f; });
  if (whole || all_fired) {
    r.quasi_live = all_fired;
    std::vector<std::string> dead;
    for (net::TransitionId t = 0; t < nt; ++t) {
      if (!fired[t]) dead.push_back(net.transition_ids[t]);
    }
    r.dead_transitions = std::move(dead);
  }

  if (whole) {
    auto comps = detail::strongly_connected(
        n, [&](StateId v) { return space.edge_begin(v + 1) - space.edge_begin(v); },
        [&](StateId v, std::uint64_t i) { return space.edge_target(space.edge_begin(v) + i); });
    r.reversible = comps.count() == 1;
    bool live = all_fired;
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
    r.live = live;
  } else if (r.deadlock_count > 0 && nt > 0) {
    r.live = false;  // a dead marking is a terminal component without any transition
  }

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
