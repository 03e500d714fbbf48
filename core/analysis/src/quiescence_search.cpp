// SPDX-License-Identifier: Apache-2.0
// The reduced search of a composition toward its quiescent markings; the header gives the argument why it is
// exact. The stubborn sets here read eq. 1 as monotone clauses over places (more tokens help an input, a read
// arc or a permissive place gate; fewer help an output under a capacity or an inhibitive place gate), so they
// serve ce and pt nets with read arcs and place gates alike, where the deadlock sets of stubborn_set.hpp do not.
#include "cellnet/analysis/quiescence_search.hpp"

#include <algorithm>
#include <cstring>
#include <optional>
#include <span>
#include <unordered_set>

#include "cellnet/net/enabling.hpp"

namespace cellnet::analysis {
namespace {

/// Static dependency tables and the closure that builds one stubborn set.
/// @note Not thread-safe: it keeps scratch space.
class QuiescenceSets {
 public:
  QuiescenceSets(const net::CompiledNet& net, const std::vector<net::PlaceId>& auxiliary)
      : net_(net), auxiliary_(auxiliary), raisers_(net.place_count()), lowerers_(net.place_count()),
        wants_more_(net.place_count()), wants_less_(net.place_count()), member_(net.transition_count(), 0) {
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

  /// Into `fire` (sized to the transitions, all false on entry, left so for the others): the enabled members of
  /// the smallest stubborn set found for a marking with a handshake under way. `enabled_mark[t]` is nonzero for
  /// the transitions enabled in `marking`.
  void choose(const std::uint32_t* marking, const std::vector<char>& enabled_mark, std::vector<char>& fire) {
    std::size_t best = SIZE_MAX;
    best_.clear();
    for (auto a : auxiliary_) {
      if (marking[a] == 0) continue;
      start();
      for (auto t : lowerers_[a]) add(t);
      const std::size_t enabled = close(marking, enabled_mark);
      if (enabled >= best) continue;
      best = enabled;
      best_.assign(members_.begin(), members_.end());
    }
    for (auto t : best_) {
      if (enabled_mark[t] != 0) fire[t] = 1;
    }
  }

 private:
  void start() {
    if (++stamp_ == 0) {
      std::fill(member_.begin(), member_.end(), 0);
      stamp_ = 1;
    }
    members_.clear();
  }

  void add(net::TransitionId t) {
    if (member_[t] == stamp_) return;
    member_[t] = stamp_;
    members_.push_back(t);
  }

  void add_all(const std::vector<net::TransitionId>& list) {
    for (auto t : list) add(t);
  }

  /// An enabled member commutes with everything outside: it brings each transition that can disable it and
  /// each one it can disable.
  void add_conflicts(net::TransitionId t) {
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
  void add_enablers(net::TransitionId t, const std::uint32_t* marking) {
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
  const std::vector<net::TransitionId>& lifters_of(const net::TransitionArcs& arcs, net::Clause clause,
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
  std::size_t close(const std::uint32_t* marking, const std::vector<char>& enabled_mark) {
    std::size_t enabled = 0;
    for (std::size_t i = 0; i < members_.size(); ++i) {
      const net::TransitionId t = members_[i];
      if (enabled_mark[t] != 0) {
        ++enabled;
        add_conflicts(t);
      } else {
        add_enablers(t, marking);
      }
    }
    return enabled;
  }

  const net::CompiledNet& net_;
  const std::vector<net::PlaceId>& auxiliary_;
  std::vector<std::vector<net::TransitionId>> raisers_;     // per place: transitions that add tokens to it
  std::vector<std::vector<net::TransitionId>> lowerers_;    // per place: transitions that take tokens from it
  std::vector<std::vector<net::TransitionId>> wants_more_;  // per place: transitions more tokens there can enable
  std::vector<std::vector<net::TransitionId>> wants_less_;  // per place: transitions fewer tokens there can enable
  std::vector<std::uint32_t> member_;
  std::vector<net::TransitionId> members_;
  std::vector<net::TransitionId> best_;
  std::uint32_t stamp_ = 0;
};

/// Hashes and compares stored markings by their counts; index `probe` is the marking being looked up.
struct MarkingKey {
  const std::vector<std::uint32_t>* tokens;
  std::size_t places;
  const std::uint32_t* probe;
  [[nodiscard]] const std::uint32_t* at(StateId s) const {
    return s == PROBE ? probe : tokens->data() + std::size_t{s} * places;
  }
  std::size_t operator()(StateId s) const {
    const std::uint32_t* m = at(s);
    std::uint64_t h = 1469598103934665603ULL;
    for (std::size_t p = 0; p < places; ++p) h = (h ^ m[p]) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
  bool operator()(StateId a, StateId b) const { return std::memcmp(at(a), at(b), places * sizeof(std::uint32_t)) == 0; }
  static constexpr StateId PROBE = UINT32_MAX;
};

}  // namespace

QuiescenceSpace QuiescenceSpace::explore(const net::CompiledNet& net, const std::vector<net::PlaceId>& auxiliary,
                                         std::uint64_t max_states, const std::function<void(std::uint64_t)>& progress) {
  QuiescenceSpace space;
  const std::size_t places = net.place_count();
  space.places_ = places;
  std::vector<std::uint32_t> probe(places);
  MarkingKey key{&space.tokens_, places, probe.data()};
  std::unordered_set<StateId, MarkingKey, MarkingKey> index(1024, key, key);
  std::vector<std::uint32_t> depth;  // breadth-first layer of each stored marking
  const auto find = [&](const std::vector<std::uint32_t>& m) -> std::optional<StateId> {
    std::copy(m.begin(), m.end(), probe.begin());
    auto it = index.find(MarkingKey::PROBE);
    return it == index.end() ? std::nullopt : std::optional<StateId>(*it);
  };
  const auto store = [&](const std::vector<std::uint32_t>& m, StateId parent, net::TransitionId via) {
    const auto s = static_cast<StateId>(space.parent_.size());
    space.tokens_.insert(space.tokens_.end(), m.begin(), m.end());
    space.parent_.push_back(parent);
    space.via_.push_back(via);
    depth.push_back(s == 0 ? 0 : depth[parent] + 1);
    index.insert(s);
    return s;
  };
  store(net.initial, 0, 0);

  QuiescenceSets sets(net, auxiliary);
  const std::span<const std::uint32_t> capacity(net.capacity);
  std::vector<std::uint32_t> m(places);
  std::vector<std::uint32_t> next(places);
  std::vector<char> enabled(net.transition_count());
  std::vector<char> fire(net.transition_count());
  std::vector<std::vector<std::uint32_t>> successors;
  std::vector<net::TransitionId> fired;
  const auto successor = [&](net::TransitionId t) {
    next = m;
    for (const auto& a : net.inputs[t]) next[a.place] -= a.weight;
    for (const auto& a : net.outputs[t]) next[a.place] += a.weight;
    return next;
  };
  for (StateId s = 0; s < space.parent_.size(); ++s) {
    space.edge_begin_.push_back(space.targets_.size());
    std::copy_n(space.tokens(s), places, m.begin());
    bool quiescent = true;
    for (auto a : auxiliary) quiescent = quiescent && m[a] == 0;
    std::size_t enabled_count = 0;
    for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
      enabled[t] = net::enabled(net::arcs_of(net, t), m, capacity, net::FreeSignals{}) ? 1 : 0;
      enabled_count += enabled[t];
      fire[t] = 0;
    }
    if (quiescent) {
      fire = enabled;
      ++space.fully_expanded_;
    } else {
      sets.choose(m.data(), enabled, fire);
    }
    for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
      if (fire[t] == 0) continue;
      const auto& target = successor(t);
      std::optional<StateId> known = find(target);
      if (!known) {
        if (max_states != 0 && space.parent_.size() >= max_states) {
          space.partial_ = true;
          continue;
        }
        known = store(target, s, t);
        if (progress && space.parent_.size() % 100'000 == 0) progress(space.parent_.size());
      }
      space.targets_.push_back(*known);
    }
  }
  space.edge_begin_.push_back(space.targets_.size());
  return space;
}

void QuiescenceSpace::marking(StateId state, std::vector<std::uint32_t>& out) const {
  out.assign(tokens(state), tokens(state) + places_);
}

std::vector<net::TransitionId> QuiescenceSpace::witness(StateId state) const {
  std::vector<net::TransitionId> out;
  for (StateId s = state; s != 0; s = parent_[s]) out.push_back(via_[s]);
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace cellnet::analysis
