// SPDX-License-Identifier: Apache-2.0
// The explorer's static preparation. A state tests only the groups watched by its marked places: each group is
// watched on a place all its members need (an unmarked sentinel rules the whole group out without looking at
// anything else), preferably one that is seldom marked.
#include "state_space/watch.hpp"

#include <algorithm>
#include <utility>

namespace cellnet::analysis::state_space {
namespace {

constexpr std::uint32_t NO_SENTINEL = UINT32_MAX;

/// The place to watch `t` on among those `usable` allows: the best sentinel is a place that is seldom marked.
/// Shared variables and resources usually start marked and stay marked most of the time, local control states do
/// not: prefer an initially empty input or read place, then a permissive place gate.
template <typename Usable>
std::uint32_t sentinel_of(const net::CompiledNet& net, net::TransitionId t, const Usable& usable) {
  std::int64_t sentinel = -1;
  for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
    for (const auto& a : *arcs) {
      if (!usable(a.place)) continue;
      if (sentinel < 0 || (net.initial[a.place] == 0 && net.initial[static_cast<std::size_t>(sentinel)] != 0)) {
        sentinel = a.place;
      }
    }
  }
  if (sentinel < 0) {
    for (const auto& g : net.permissive[t]) {
      if (g.kind == net::GateKind::PLACE && usable(g.index)) {
        sentinel = g.index;
        break;
      }
    }
  }
  return sentinel < 0 ? NO_SENTINEL : static_cast<std::uint32_t>(sentinel);
}

/// The transitions not `blocked` by effect (inputs and outputs), in the order of their first member.
std::vector<std::vector<net::TransitionId>> by_effect(const net::CompiledNet& net, const std::vector<bool>& blocked) {
  using Arcs = std::vector<std::pair<net::PlaceId, std::uint32_t>>;
  auto arcs_of = [](const std::vector<net::WeightedPlace>& arcs) {
    Arcs out;
    for (const auto& a : arcs) out.emplace_back(a.place, a.weight);
    std::sort(out.begin(), out.end());
    return out;
  };
  std::map<std::pair<Arcs, Arcs>, std::uint32_t> effect_of;
  std::vector<std::vector<net::TransitionId>> effects;
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    if (blocked[t]) continue;
    auto [it, fresh] = effect_of.try_emplace({arcs_of(net.inputs[t]), arcs_of(net.outputs[t])},
                                             static_cast<std::uint32_t>(effects.size()));
    if (fresh) effects.emplace_back();
    effects[it->second].push_back(t);
  }
  return effects;
}

/// Groups of transitions, each with the place it is watched on (NO_SENTINEL: tested in every state).
struct Groups {
  std::vector<std::vector<net::TransitionId>> members;
  std::vector<std::uint32_t> watched;

  void add(std::vector<net::TransitionId> group, std::uint32_t place) {
    members.push_back(std::move(group));
    watched.push_back(place);
  }
};

/// One group per effect, watched on a place all its members need; an effect without one (members without a
/// common input, say) makes a group per sentinel of its members.
Groups group_effects(const net::CompiledNet& net, const std::vector<std::vector<net::TransitionId>>& effects) {
  Groups groups;
  std::vector<std::uint32_t> needed_by(net.place_count(), 0);  // members of the effect at hand that need the place
  std::vector<std::int64_t> counted(net.place_count(), -1);    // the last member counted for the place
  for (const auto& members : effects) {
    std::vector<net::PlaceId> touched;
    for (const net::TransitionId t : members) {
      auto need = [&](net::PlaceId p) {
        if (counted[p] == static_cast<std::int64_t>(t)) return;
        counted[p] = t;
        if (needed_by[p]++ == 0) touched.push_back(p);
      };
      for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
        for (const auto& a : *arcs) need(a.place);
      }
      for (const auto& g : net.permissive[t]) {
        if (g.kind == net::GateKind::PLACE) need(g.index);
      }
    }
    const std::uint32_t shared =
        sentinel_of(net, members.front(), [&](net::PlaceId p) { return needed_by[p] == members.size(); });
    if (shared != NO_SENTINEL || members.size() == 1) {
      groups.add(members, shared);
    } else {
      std::map<std::uint32_t, std::size_t> group_on;
      for (const net::TransitionId t : members) {
        const std::uint32_t own = sentinel_of(net, t, [](net::PlaceId) { return true; });
        auto [it, fresh] = group_on.try_emplace(own, groups.members.size());
        if (fresh) groups.add({}, own);
        groups.members[it->second].push_back(t);
      }
    }
    for (const net::PlaceId p : touched) needed_by[p] = 0;
  }
  return groups;
}

/// The groups as flat lists: members per group, groups per watched place.
Watch flatten(const Groups& groups, std::size_t places) {
  Watch w;
  std::vector<std::vector<std::uint32_t>> per(places);
  for (std::uint32_t g = 0; g < groups.members.size(); ++g) {
    w.member_begin.push_back(static_cast<std::uint32_t>(w.members.size()));
    w.members.insert(w.members.end(), groups.members[g].begin(), groups.members[g].end());
    if (groups.watched[g] == NO_SENTINEL) {
      w.always.push_back(g);
    } else {
      per[groups.watched[g]].push_back(g);
    }
  }
  w.member_begin.push_back(static_cast<std::uint32_t>(w.members.size()));
  w.begin.resize(places + 1, 0);
  for (std::size_t p = 0; p < places; ++p) {
    w.begin[p] = static_cast<std::uint32_t>(w.list.size());
    w.list.insert(w.list.end(), per[p].begin(), per[p].end());
  }
  w.begin[places] = static_cast<std::uint32_t>(w.list.size());
  return w;
}

}  // namespace

std::vector<bool> blocked_by_gates(const net::CompiledNet& net, const std::map<std::string, bool>& fixed) {
  std::vector<bool> blocked(net.transition_count(), false);
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto& g : net.permissive[t]) {
      if (g.kind == net::GateKind::PLACE) continue;
      auto it = fixed.find(net.signals[g.index].name);
      if (it != fixed.end() && !it->second) blocked[t] = true;
      for (const auto& h : net.inhibitive[t]) {
        if (h.kind == g.kind && h.index == g.index) blocked[t] = true;  // must be true and false at once
      }
    }
    for (const auto& g : net.inhibitive[t]) {
      if (g.kind == net::GateKind::PLACE) continue;
      auto it = fixed.find(net.signals[g.index].name);
      if (it != fixed.end() && it->second) blocked[t] = true;
    }
  }
  return blocked;
}

Watch make_watch(const net::CompiledNet& net, const std::vector<bool>& blocked) {
  return flatten(group_effects(net, by_effect(net, blocked)), net.place_count());
}

bool bit_store_possible(const net::CompiledNet& net) {
  for (std::size_t p = 0; p < net.place_count(); ++p) {
    if (net.initial[p] > 1) return false;
    if (net.semantics == net::Semantics::CE && net.capacity[p] != 1) return false;
  }
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto* arcs : {&net.inputs[t], &net.outputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) {
        if (a.weight != 1) return false;
      }
    }
    // A place both consumed and produced with another weight stays a plain input and output.
    for (const auto& in : net.inputs[t]) {
      for (const auto& out : net.outputs[t]) {
        if (in.place == out.place) return false;
      }
    }
  }
  return true;
}

}  // namespace cellnet::analysis::state_space
