// SPDX-License-Identifier: Apache-2.0
// The conserved sets are the components of the places that one transition changes together (union-find), kept
// when every transition's changes on the component sum to zero: the weight-1 p-invariants of state-machine-like
// parts (one process's local states, a mutex and the places that hold it). They are found in time linear in
// the arcs, where the Farkas algorithm gives up on nets like TokenRing-PT-015 (3,616 transitions).
#include "cellnet/analysis/deadlock_proof.hpp"

#include <cassert>
#include <map>
#include <numeric>

#include "cellnet/analysis/structural.hpp"
#include "clause_search.hpp"

namespace cellnet::analysis {
namespace {

using detail::Literal;

/// Union-find over places.
class Components {
 public:
  explicit Components(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0U); }
  std::uint32_t root(std::uint32_t p) {
    while (parent_[p] != p) p = parent_[p] = parent_[parent_[p]];
    return p;
  }
  void join(std::uint32_t a, std::uint32_t b) { parent_[root(a)] = root(b); }

 private:
  std::vector<std::uint32_t> parent_;
};

/// Per transition: its token change per place it changes (read arcs change nothing).
std::vector<std::map<std::uint32_t, std::int64_t>> changes_of(const net::CompiledNet& net) {
  std::vector<std::map<std::uint32_t, std::int64_t>> changes(net.transition_count());
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto& a : net.inputs[t]) changes[t][a.place] -= a.weight;
    for (const auto& a : net.outputs[t]) changes[t][a.place] += a.weight;
    std::erase_if(changes[t], [](const auto& change) { return change.second == 0; });
  }
  return changes;
}

/// The conserved sets of places that start with a token, as lists of places.
std::vector<std::vector<std::uint32_t>> marked_conserved_sets(const net::CompiledNet& net) {
  const auto changes = changes_of(net);
  Components components(net.place_count());
  for (const auto& change : changes) {
    for (const auto& [p, d] : change) components.join(p, change.begin()->first);
  }
  std::vector<bool> conserved(net.place_count(), true);  // per root
  for (const auto& change : changes) {
    std::map<std::uint32_t, std::int64_t> sum;  // per root
    for (const auto& [p, d] : change) sum[components.root(p)] += d;
    for (const auto& [root, s] : sum) {
      if (s != 0) conserved[root] = false;
    }
  }
  std::map<std::uint32_t, std::vector<std::uint32_t>> members;
  std::map<std::uint32_t, bool> marked;
  for (std::uint32_t p = 0; p < net.place_count(); ++p) {
    const std::uint32_t root = components.root(p);
    if (!conserved[root]) continue;
    members[root].push_back(p);
    marked[root] = marked[root] || net.initial[p] > 0;
  }
  std::vector<std::vector<std::uint32_t>> sets;
  for (auto& [root, places] : members) {
    if (marked[root]) sets.push_back(std::move(places));
  }
  return sets;
}

/// The supports of the semi-positive p-invariants that start with a token (Farkas), on nets small enough for
/// their dense matrix (the bounds implicit_places.hpp uses: 2 million places x transitions, 400 invariants).
std::vector<std::vector<std::uint32_t>> marked_invariants(const net::CompiledNet& net) {
  std::vector<std::vector<std::uint32_t>> sets;
  if (net.place_count() * net.transition_count() > 2'000'000) return sets;
  for (const auto& invariant : p_invariants(net, 400).invariants) {
    if (invariant.tokens <= 0) continue;
    std::vector<std::uint32_t> support;
    for (const auto& [id, w] : invariant.weights) support.push_back(static_cast<std::uint32_t>(net.find_place(id)));
    sets.push_back(std::move(support));
  }
  return sets;
}

}  // namespace

bool deadlock_proof_applies(const net::CompiledNet& net) {
  if (net.semantics != net::Semantics::PT) return false;
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    if (!net.permissive[t].empty() || !net.inhibitive[t].empty()) return false;
    for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) {
        if (a.weight != 1) return false;
      }
    }
  }
  return true;
}

bool proves_deadlock_free(const net::CompiledNet& net, std::uint64_t max_decisions) {
  assert(deadlock_proof_applies(net));
  // Variable p true: place p is empty (in E).
  std::vector<std::vector<Literal>> clauses;
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    std::vector<Literal> held_back;  // empty when t needs nothing: it is always enabled
    for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) held_back.push_back(detail::positive(a.place));
    }
    clauses.push_back(std::move(held_back));
  }
  const auto proved = [&](const std::vector<std::vector<std::uint32_t>>& sets) {
    for (const auto& set : sets) {
      std::vector<Literal> keeps_a_token;
      for (const std::uint32_t p : set) keeps_a_token.push_back(detail::negative(p));
      clauses.push_back(std::move(keeps_a_token));
    }
    return detail::satisfiable(static_cast<std::uint32_t>(net.place_count()), clauses, max_decisions) ==
           detail::Satisfiable::NO;
  };
  // The cheap sets first; the invariants only when they are not enough (TokenRing-PT-015 needs none).
  return proved(marked_conserved_sets(net)) || proved(marked_invariants(net));
}

}  // namespace cellnet::analysis
