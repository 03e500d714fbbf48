// SPDX-License-Identifier: Apache-2.0
// Structural reduction for the deadlock question. The net is copied into pre/post incidence maps (a read arc is
// a side loop: the place in both), the rules rewrite the copy, and the copy is compiled again.
//
// Why both agglomerations keep dead markings. Both fuse over an initially empty place p whose producers H each put
// one token on p and neither take nor read it, and whose consumers F each take only p's one token and put none
// back; post-agglomeration has |H| = 1, pre-agglomeration |F| = 1. A marking with a token on p enables every f
// in F, so no dead marking marks p; in a marking with p empty, h is enabled exactly when h.f is (h.f needs
// what h needs: f's only input is p), and every other transition is unchanged (none touches p), so a marking
// is dead in the reduced net exactly when it is dead in the original. Every run of the original to a dead
// marking can be reordered so that each f fires right after the h whose token it takes (p is empty at the
// end, so each token put on p is taken): f takes nothing anyone else needs (only p, which only F takes) and
// under pt firing f earlier only adds tokens sooner, which disables nothing. So the reduced net reaches the
// same dead markings. Implicit places go first, found on the original net (implicit_places.cpp says why each
// is exact).
#include "cellnet/analysis/structural_reduction.hpp"

#include <cassert>
#include <map>
#include <set>

#include "cellnet/net/net.hpp"

namespace cellnet::analysis {
namespace {

using Arcs = std::map<net::PlaceId, std::uint32_t>;  // place -> weight

/// The net being reduced: transitions by index, removed ones marked dead.
struct Incidence {
  std::vector<Arcs> pre;   // per transition: what it needs (consumed or read)
  std::vector<Arcs> post;  // per transition: what it puts back or adds
  std::vector<std::string> id;
  std::vector<std::vector<std::string>> fires;  // the original transitions it stands for
  std::vector<bool> alive;
  std::vector<bool> place_alive;
};

Incidence incidence_of(const net::CompiledNet& net) {
  Incidence in;
  const std::size_t nt = net.transition_count();
  in.pre.resize(nt);
  in.post.resize(nt);
  for (net::TransitionId t = 0; t < nt; ++t) {
    for (const auto& a : net.inputs[t]) in.pre[t][a.place] += a.weight;
    for (const auto& a : net.outputs[t]) in.post[t][a.place] += a.weight;
    for (const auto& a : net.reads[t]) {
      in.pre[t][a.place] += a.weight;
      in.post[t][a.place] += a.weight;
    }
    in.id.push_back(net.transition_ids[t]);
    in.fires.push_back({net.transition_ids[t]});
  }
  in.alive.assign(nt, true);
  in.place_alive.assign(net.place_count(), true);
  return in;
}

/// Removes the implicit places of `net` that may go from the incidence, and records them.
void remove_implicit_places(const net::CompiledNet& net, const std::vector<bool>& removable, Incidence& in,
                            StructuralRemoval& removed) {
  removed.implicit_places = find_implicit_places(net, removable);
  for (const auto& implicit : removed.implicit_places) {
    const auto p = static_cast<net::PlaceId>(net.find_place(implicit.place));
    in.place_alive[p] = false;
    for (auto& arcs : in.pre) arcs.erase(p);
    for (auto& arcs : in.post) arcs.erase(p);
  }
}

/// Removes the transitions that can never fire: some place they need is never marked by any firing
/// sequence (an over-approximation of the markable places: weights ignored, so what it removes is dead).
void remove_dead_transitions(const net::CompiledNet& net, Incidence& in, StructuralRemoval& removed) {
  std::vector<bool> markable(net.place_count());
  for (std::size_t p = 0; p < net.place_count(); ++p) markable[p] = net.initial[p] > 0;
  std::vector<bool> can_fire(in.pre.size(), false);
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t t = 0; t < in.pre.size(); ++t) {
      if (can_fire[t]) continue;
      bool all = true;
      for (const auto& [p, w] : in.pre[t]) all = all && markable[p];
      if (!all) continue;
      can_fire[t] = true;
      grew = true;
      for (const auto& [p, w] : in.post[t]) markable[p] = true;
    }
  }
  for (std::size_t t = 0; t < in.pre.size(); ++t) {
    if (can_fire[t]) continue;
    in.alive[t] = false;
    removed.dead_transitions.push_back(in.id[t]);
  }
}

/// Whether transition f can be fused after h over place p: it takes only p's one token and puts none back.
bool takes_only(const Incidence& in, std::size_t f, net::PlaceId p) {
  const Arcs& pre = in.pre[f];
  return pre.size() == 1 && pre.begin()->first == p && pre.begin()->second == 1 && in.post[f].count(p) == 0;
}

/// The live transitions that put tokens on p (a read arc counts: it puts its token back) and those that take
/// or read p.
struct Neighbours {
  std::vector<std::size_t> producers;
  std::vector<std::size_t> consumers;
};

Neighbours neighbours_of(const Incidence& in, net::PlaceId p) {
  Neighbours n;
  for (std::size_t t = 0; t < in.pre.size(); ++t) {
    if (!in.alive[t]) continue;
    if (in.post[t].count(p) != 0) n.producers.push_back(t);
    if (in.pre[t].count(p) != 0) n.consumers.push_back(t);
  }
  return n;
}

/// Whether h puts exactly one token on p and neither takes nor reads it.
bool gives_one(const Incidence& in, std::size_t h, net::PlaceId p) {
  return in.pre[h].count(p) == 0 && in.post[h].at(p) == 1;
}

/// Adds the transition h.f: h's inputs, h's outputs but p's token, f's outputs; f takes only p's token.
void add_fused(Incidence& in, std::size_t h, std::size_t f, net::PlaceId p, std::set<std::string>& ids) {
  Arcs post = in.post[h];
  post.erase(p);
  for (const auto& [q, w] : in.post[f]) post[q] += w;
  std::string id = in.id[h] + "." + in.id[f];
  for (int n = 2; ids.count(id) != 0; ++n) id = in.id[h] + "." + in.id[f] + "#" + std::to_string(n);
  ids.insert(id);
  std::vector<std::string> fires = in.fires[h];
  fires.insert(fires.end(), in.fires[f].begin(), in.fires[f].end());
  in.pre.push_back(in.pre[h]);
  in.post.push_back(std::move(post));
  in.id.push_back(std::move(id));
  in.fires.push_back(std::move(fires));
  in.alive.push_back(true);
}

/// Replaces every pair of a producer in H and a consumer in F of p by its fused transition, and p goes.
void fuse_all(Incidence& in, const Neighbours& n, net::PlaceId p, std::set<std::string>& ids) {
  for (const std::size_t h : n.producers) {
    for (const std::size_t f : n.consumers) add_fused(in, h, f, p, ids);
  }
  for (const std::size_t h : n.producers) in.alive[h] = false;
  for (const std::size_t f : n.consumers) in.alive[f] = false;
  in.place_alive[p] = false;
}

/// The producers and consumers of p when both agglomeration rules' common conditions hold: p is kept and
/// initially empty, it has producers, each puts one token on it and neither takes nor reads it, and each
/// consumer takes only p's one token and puts none back.
std::optional<Neighbours> agglomerable(const net::CompiledNet& net, net::PlaceId p, const Incidence& in) {
  if (!in.place_alive[p] || net.initial[p] != 0) return std::nullopt;
  Neighbours n = neighbours_of(in, p);
  if (n.producers.empty() || n.consumers.empty()) return std::nullopt;
  for (const std::size_t h : n.producers) {
    if (!gives_one(in, h, p)) return std::nullopt;
  }
  for (const std::size_t f : n.consumers) {
    if (!takes_only(in, f, p)) return std::nullopt;
  }
  return n;
}

/// Applies post-agglomeration to one place if its rule holds (one producer, any consumers); true when it did.
bool post_agglomerate(const net::CompiledNet& net, net::PlaceId p, Incidence& in, std::set<std::string>& ids) {
  const auto n = agglomerable(net, p, in);
  if (!n || n->producers.size() != 1) return false;
  fuse_all(in, *n, p, ids);
  return true;
}

/// Applies pre-agglomeration to one place if its rule holds (one consumer f, several producers): f is fused
/// into each producer. True when it did.
bool pre_agglomerate(const net::CompiledNet& net, net::PlaceId p, Incidence& in, std::set<std::string>& ids) {
  const auto n = agglomerable(net, p, in);
  if (!n || n->consumers.size() != 1) return false;
  fuse_all(in, *n, p, ids);
  return true;
}

/// The incidence as a pt net (the compiler turns equal side loops back into read arcs).
net::Net net_of(const net::CompiledNet& original, const Incidence& in) {
  net::Net out;
  out.name = original.name;
  out.file = original.file;
  out.semantics = net::Semantics::PT;
  out.semantics_given = true;
  for (std::size_t p = 0; p < original.place_count(); ++p) {
    if (!in.place_alive[p]) continue;
    net::Place place;
    place.id = original.place_ids[p];
    place.tokens = original.initial[p];
    place.capacity = net::UNBOUNDED;
    out.places.push_back(std::move(place));
  }
  for (std::size_t t = 0; t < in.pre.size(); ++t) {
    if (!in.alive[t]) continue;
    net::Transition tr;
    tr.id = in.id[t];
    for (const auto& [p, w] : in.pre[t]) tr.inputs.push_back(net::Arc{original.place_ids[p], w, {}});
    for (const auto& [p, w] : in.post[t]) tr.outputs.push_back(net::Arc{original.place_ids[p], w, {}});
    out.transitions.push_back(std::move(tr));
  }
  return out;
}

/// The reduced net compiled from the incidence, with what each of its transitions stands for.
ReducedNet finish(const net::CompiledNet& net, const Incidence& in, ReducedNet reduced) {
  reduced.net = net::compile(net_of(net, in), net::Semantics::PT);
  for (std::size_t t = 0; t < in.pre.size(); ++t) {
    if (in.alive[t]) reduced.fires.push_back(in.fires[t]);
  }
  reduced.removed.transitions_after = reduced.net->transition_count();
  return reduced;
}

}  // namespace

std::vector<std::string> ReducedNet::original_witness(const std::vector<std::string>& witness) const {
  std::vector<std::string> out;
  for (const auto& id : witness) {
    const auto t = net->find_transition(id);
    assert(t >= 0 && "a witness of the reduced net names its transitions");
    const auto& seq = fires[static_cast<std::size_t>(t)];
    out.insert(out.end(), seq.begin(), seq.end());
  }
  return out;
}

void ReducedNet::complete_marking(std::map<std::string, std::uint32_t>& marking) const {
  const auto tokens_of = [&](const std::string& place) {
    const auto it = marking.find(place);
    return it == marking.end() ? 0U : it->second;
  };
  // A term may be another removed place (p11 = p13, p13 = p17, ... in Eratosthenes-PT-020), so each pass
  // recomputes every removed place from the marking so far; the values only grow (non-negative terms), and a
  // chain of n removed places settles after n passes.
  for (std::size_t pass = 0; pass <= removed.implicit_places.size(); ++pass) {
    bool changed = false;
    for (const auto& implicit : removed.implicit_places) {
      const std::uint32_t k = implicit.tokens(tokens_of);
      if (k == tokens_of(implicit.place)) continue;
      marking[implicit.place] = k;
      changed = true;
    }
    if (!changed) return;
  }
}

bool structural_reduction_applies(const net::CompiledNet& net) {
  if (net.semantics != net::Semantics::PT) return false;
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    if (!net.permissive[t].empty() || !net.inhibitive[t].empty()) return false;
  }
  return true;
}

std::optional<ReducedNet> reduce_for_deadlocks(const net::CompiledNet& net) {
  assert(structural_reduction_applies(net));
  Incidence in = incidence_of(net);
  ReducedNet reduced;
  reduced.removed.transitions_before = net.transition_count();
  remove_implicit_places(net, std::vector<bool>(net.place_count(), true), in, reduced.removed);
  remove_dead_transitions(net, in, reduced.removed);
  std::set<std::string> ids(net.transition_ids.begin(), net.transition_ids.end());
  // Each agglomeration removes a place and one transition net (|H| + |F| go, |H| x |F| fused ones come, one
  // of the two sets holding a single transition), so this ends. Implicit places and dead transitions do not
  // come back: agglomeration adds no place, and h.f needs what h needs, so it can fire when h can.
  for (bool changed = true; changed;) {
    changed = false;
    for (net::PlaceId p = 0; p < net.place_count(); ++p) {
      if (post_agglomerate(net, p, in, ids)) {
        reduced.removed.places.push_back(net.place_ids[p]);
      } else if (pre_agglomerate(net, p, in, ids)) {
        reduced.removed.pre_agglomerated.push_back(net.place_ids[p]);
      } else {
        continue;
      }
      changed = true;
    }
  }
  if (reduced.removed.places.empty() && reduced.removed.pre_agglomerated.empty() &&
      reduced.removed.dead_transitions.empty() && reduced.removed.implicit_places.empty()) {
    return std::nullopt;
  }
  return finish(net, in, std::move(reduced));
}

std::optional<ReducedNet> reduce_implicit_places(const net::CompiledNet& net, const std::vector<bool>& kept) {
  assert(structural_reduction_applies(net));
  assert(kept.size() == net.place_count());
  Incidence in = incidence_of(net);
  ReducedNet reduced;
  reduced.removed.transitions_before = net.transition_count();
  std::vector<bool> removable(net.place_count());
  for (std::size_t p = 0; p < removable.size(); ++p) removable[p] = !kept[p];
  remove_implicit_places(net, removable, in, reduced.removed);
  if (reduced.removed.implicit_places.empty()) return std::nullopt;
  return finish(net, in, std::move(reduced));
}

}  // namespace cellnet::analysis
