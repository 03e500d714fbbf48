// SPDX-License-Identifier: Apache-2.0
// The reduced search of a composition toward its quiescent markings; the header gives the argument why it is
// exact. The stubborn sets here read eq. 1 as monotone clauses over places (more tokens help an input, a read
// arc or a permissive place gate; fewer help an output under a capacity or an inhibitive place gate), so they
// serve ce and pt nets with read arcs and place gates alike, where the deadlock sets of stubborn_set.hpp do not.
#include "cellnet/analysis/quiescence_search.hpp"

#include <algorithm>

namespace cellnet::analysis {

QuiescenceSets::QuiescenceSets(const net::CompiledNet& net, std::vector<net::PlaceId> auxiliary)
    : net_(net), auxiliary_(std::move(auxiliary)), raisers_(net.place_count()), lowerers_(net.place_count()),
      wants_more_(net.place_count()), wants_less_(net.place_count()), member_(net.transition_count(), 0),
      enabled_mark_(net.transition_count(), 0) {
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    std::vector<std::int64_t> delta(net.place_count(), 0);
    for (const auto& a : net.inputs[t]) delta[a.place] -= a.weight;
    for (const auto& a : net.outputs[t]) delta[a.place] += a.weight;
    for (net::PlaceId p = 0; p < net.place_count(); ++p) {
      if (delta[p] > 0) raisers_[p].push_back(t);
      if (delta[p] < 0) lowerers_[p].push_back(t);
    }
    const auto arcs = net::arcs_of(net, t);
    for (const auto& a : net.inputs[t]) wants_more_[a.place].push_back(t);
    for (const auto& a : net.reads[t]) wants_more_[a.place].push_back(t);
    for (const auto& a : net.outputs[t]) {
      if (net.capacity[a.place] != net::UNBOUNDED && !net::consumes(arcs, a.place)) wants_less_[a.place].push_back(t);
    }
    for (const auto& g : net.permissive[t]) {
      if (g.kind == net::GateKind::PLACE) wants_more_[g.index].push_back(t);
    }
    for (const auto& g : net.inhibitive[t]) {
      if (g.kind == net::GateKind::PLACE) wants_less_[g.index].push_back(t);
    }
  }
}

void QuiescenceSets::choose(const std::uint32_t* marking, std::span<const net::TransitionId> enabled,
                            std::vector<char>& fire) {
  fire.assign(net_.transition_count(), 0);
  const bool quiescent = std::none_of(auxiliary_.begin(), auxiliary_.end(), [&](net::PlaceId a) { return marking[a] != 0; });
  if (quiescent) {
    for (const net::TransitionId t : enabled) fire[t] = 1;
    return;
  }
  for (const net::TransitionId t : enabled) enabled_mark_[t] = 1;
  std::size_t best = SIZE_MAX;
  best_.clear();
  for (auto a : auxiliary_) {
    if (marking[a] == 0) continue;
    start();
    add_all(lowerers_[a]);
    const std::size_t members_enabled = close(marking);
    if (members_enabled >= best) continue;
    best = members_enabled;
    best_.assign(members_.begin(), members_.end());
  }
  for (auto t : best_) {
    if (enabled_mark_[t] != 0) fire[t] = 1;
  }
  for (const net::TransitionId t : enabled) enabled_mark_[t] = 0;
}

void QuiescenceSets::start() {
  if (++stamp_ == 0) {
    std::fill(member_.begin(), member_.end(), 0);
    stamp_ = 1;
  }
  members_.clear();
}

void QuiescenceSets::add(net::TransitionId t) {
  if (member_[t] == stamp_) return;
  member_[t] = stamp_;
  members_.push_back(t);
}

void QuiescenceSets::add_all(const std::vector<net::TransitionId>& list) {
  for (auto t : list) add(t);
}

/// An enabled member commutes with everything outside: it brings each transition that can disable it and each
/// one it can disable.
void QuiescenceSets::add_conflicts(net::TransitionId t) {
  const auto arcs = net::arcs_of(net_, t);
  for (const auto& a : arcs.inputs) add_all(lowerers_[a.place]);
  for (const auto& a : arcs.reads) add_all(lowerers_[a.place]);
  for (const auto& a : arcs.outputs) {
    if (net_.capacity[a.place] != net::UNBOUNDED && !net::consumes(arcs, a.place)) add_all(raisers_[a.place]);
  }
  for (const auto& g : arcs.permissive) {
    if (g.kind == net::GateKind::PLACE) add_all(lowerers_[g.index]);
  }
  for (const auto& g : arcs.inhibitive) {
    if (g.kind == net::GateKind::PLACE) add_all(raisers_[g.index]);
  }
  // What t's own firing can disable: the places it lowers and raises, read the other way round.
  for (const auto& a : arcs.inputs) add_all(wants_more_[a.place]);
  for (const auto& a : arcs.outputs) add_all(wants_less_[a.place]);
}

/// A disabled member stays disabled until one of the transitions that can lift a clause of eq. 1 refusing it
/// fires: of its refusing clauses the one whose lifters add the fewest new members.
void QuiescenceSets::add_enablers(net::TransitionId t, const std::uint32_t* marking) {
  const auto arcs = net::arcs_of(net_, t);
  const std::span<const std::uint32_t> capacity(net_.capacity);
  const std::vector<net::TransitionId>* cheapest = nullptr;
  std::size_t cheapest_new = SIZE_MAX;
  net::each_refusal(arcs, marking, capacity, net::FreeSignals{}, [&](net::Clause clause, std::uint32_t i) {
    const std::vector<net::TransitionId>& lifters = lifters_of(arcs, clause, i);
    const auto fresh = static_cast<std::size_t>(
        std::count_if(lifters.begin(), lifters.end(), [&](net::TransitionId u) { return member_[u] != stamp_; }));
    if (fresh < cheapest_new) {
      cheapest_new = fresh;
      cheapest = &lifters;
    }
    return fresh != 0;
  });
  if (cheapest != nullptr) add_all(*cheapest);
}

/// The transitions whose firing can lift refusing clause `clause` (the `i`-th arc or gate of its list).
const std::vector<net::TransitionId>& QuiescenceSets::lifters_of(const net::TransitionArcs& arcs, net::Clause clause,
                                                                 std::uint32_t i) const {
  switch (clause) {
    case net::Clause::INPUT_SHORT: return raisers_[arcs.inputs[i].place];
    case net::Clause::READ_SHORT: return raisers_[arcs.reads[i].place];
    case net::Clause::OUTPUT_FULL: return lowerers_[arcs.outputs[i].place];
    case net::Clause::PERMISSIVE_FALSE: return raisers_[arcs.permissive[i].index];
    case net::Clause::INHIBITIVE_TRUE: break;
  }
  return lowerers_[arcs.inhibitive[i].index];
}

/// Closes the set; returns how many of its members are enabled.
std::size_t QuiescenceSets::close(const std::uint32_t* marking) {
  std::size_t enabled = 0;
  for (std::size_t i = 0; i < members_.size(); ++i) {
    const net::TransitionId t = members_[i];
    if (enabled_mark_[t] != 0) {
      ++enabled;
      add_conflicts(t);
    } else {
      add_enablers(t, marking);
    }
  }
  return enabled;
}

StateSpace explore_toward_quiescence(const net::CompiledNet& net, const std::vector<net::PlaceId>& auxiliary,
                                     ExploreOptions options) {
  QuiescenceSets sets(net, auxiliary);
  options.keep_graph = true;
  options.keep_parents = true;
  options.threads = 1;
  options.reduce = [&sets](const std::uint32_t* marking, std::span<const net::TransitionId> enabled,
                           std::vector<char>& fire) { sets.choose(marking, enabled, fire); };
  return StateSpace::explore(net, options);
}

}  // namespace cellnet::analysis
