// SPDX-License-Identifier: Apache-2.0
// Implicit places. Why a place p found here holds back no firing: in every reachable marking m,
// d m(p) = sum c_q m(q) + K with every c_q >= 0 (the combination is an invariant of the net, so it holds
// wherever the net goes). When a transition t's other input and read places hold their weights W_q, the sum is
// at least sum c_q W_q + K, and the check asks that this be at least d W_p: then p holds W_p too. So t is
// enabled exactly when its arcs from the other places allow it, the net without p fires the same sequences, and
// every such place can go at once (each check is about the original net's reachable markings).
#include "cellnet/analysis/implicit_places.hpp"

#include <algorithm>
#include <map>
#include <optional>

#include "cellnet/analysis/structural.hpp"

namespace cellnet::analysis {
namespace {

/// Largest places x transitions for which the p-invariants are computed (their incidence matrix is dense).
constexpr std::size_t MAX_INVARIANT_CELLS = 2'000'000;
/// Most pairs of invariants tried as differences, over all places.
constexpr std::size_t MAX_INVARIANT_PAIRS = 200'000;

using Row = std::map<net::TransitionId, std::int64_t>;  // transition -> tokens added (negative: taken)

/// Per place: its incidence row (read arcs add nothing) and per transition what it needs (consumed or read).
struct Rows {
  std::vector<Row> change;
  std::vector<std::map<net::TransitionId, std::int64_t>> needs;
};

Rows rows_of(const net::CompiledNet& net) {
  Rows rows;
  rows.change.resize(net.place_count());
  rows.needs.resize(net.place_count());
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto& a : net.inputs[t]) {
      rows.change[a.place][t] -= a.weight;
      rows.needs[a.place][t] += a.weight;
    }
    for (const auto& a : net.outputs[t]) rows.change[a.place][t] += a.weight;
    for (const auto& a : net.reads[t]) rows.needs[a.place][t] += a.weight;
  }
  for (auto& row : rows.change) std::erase_if(row, [](const auto& entry) { return entry.second == 0; });
  return rows;
}

/// A combination d m(p) = sum c_q m(q) + K, by place number.
struct Combination {
  std::map<net::PlaceId, std::int64_t> terms;
  std::int64_t constant = 0;
  std::int64_t divisor = 1;
};

/// Whether p, with this combination, is marked enough for every transition that needs it whenever that
/// transition's other places are.
bool never_holds_back(const net::CompiledNet& net, const Rows& rows, net::PlaceId p, const Combination& c) {
  for (const auto& [t, weight] : rows.needs[p]) {
    std::int64_t least = c.constant;
    for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) {
        const auto it = c.terms.find(a.place);
        if (it != c.terms.end()) least += it->second * a.weight;
      }
    }
    if (least < c.divisor * weight) return false;
  }
  return true;
}

/// A semi-positive p-invariant: dense weights for look-up, and its support.
struct Semiflow {
  std::vector<std::int64_t> weight;
  std::vector<net::PlaceId> support;
};

/// y1 - k y2 as a combination for p (y1(p) > 0 = y2(p)), or nullopt when no k >= 1 makes every other
/// coefficient non-negative.
std::optional<Combination> difference(const Semiflow& y1, const Semiflow& y2, const net::CompiledNet& net,
                                      net::PlaceId p) {
  std::int64_t k = 0;
  for (const net::PlaceId q : y1.support) {
    if (q == p) continue;
    if (y2.weight[q] == 0) return std::nullopt;
    k = std::max(k, (y1.weight[q] + y2.weight[q] - 1) / y2.weight[q]);
  }
  Combination c;
  c.divisor = y1.weight[p];
  c.constant = y1.weight[p] * net.initial[p];
  for (const net::PlaceId q : y2.support) c.terms[q] = k * y2.weight[q];
  for (const net::PlaceId q : y1.support) {
    if (q != p) c.terms[q] -= y1.weight[q];
  }
  std::erase_if(c.terms, [](const auto& term) { return term.second == 0; });
  for (const auto& [q, coefficient] : c.terms) c.constant -= coefficient * net.initial[q];
  return c;
}

/// The sum of invariants without p that covers y1's other places (each added as often as needed), or nullopt
/// when one of them is in no such invariant. A sum of invariants is one.
std::optional<Semiflow> cover(const Semiflow& y1, const std::vector<Semiflow>& invariants, net::PlaceId p) {
  Semiflow sum;
  sum.weight.assign(y1.weight.size(), 0);
  for (const net::PlaceId q : y1.support) {
    if (q == p || sum.weight[q] >= y1.weight[q]) continue;
    const auto it = std::find_if(invariants.begin(), invariants.end(),
                                 [&](const Semiflow& y) { return y.weight[p] == 0 && y.weight[q] > 0; });
    if (it == invariants.end()) return std::nullopt;
    const std::int64_t times = (y1.weight[q] - sum.weight[q] + it->weight[q] - 1) / it->weight[q];
    for (const net::PlaceId r : it->support) {
      if (sum.weight[r] == 0) sum.support.push_back(r);
      sum.weight[r] += times * it->weight[r];
    }
  }
  return sum;
}

/// The semi-positive p-invariants, when the net is small enough to compute them.
std::vector<Semiflow> semiflows(const net::CompiledNet& net, std::size_t limit) {
  std::vector<Semiflow> out;
  if (net.place_count() * net.transition_count() > MAX_INVARIANT_CELLS) return out;
  for (const auto& inv : p_invariants(net, limit).invariants) {
    Semiflow y;
    y.weight.assign(net.place_count(), 0);
    for (const auto& [id, w] : inv.weights) {
      const auto q = static_cast<net::PlaceId>(net.find_place(id));
      y.weight[q] = w;
      y.support.push_back(q);
    }
    out.push_back(std::move(y));
  }
  return out;
}

}  // namespace

std::vector<ImplicitPlace> find_implicit_places(const net::CompiledNet& net, const std::vector<bool>& removable,
                                                std::size_t max_invariants) {
  const Rows rows = rows_of(net);
  const auto invariants = semiflows(net, max_invariants);
  // Pairs of invariants tried, over all places: bounds the work on nets with many invariants.
  std::size_t pairs_left = MAX_INVARIANT_PAIRS;
  // Places with the same incidence row, for the second kind.
  std::map<Row, std::vector<net::PlaceId>> same_row;
  for (net::PlaceId p = 0; p < net.place_count(); ++p) same_row[rows.change[p]].push_back(p);

  std::vector<bool> removed(net.place_count(), false);
  std::vector<ImplicitPlace> out;
  const auto uses_removed = [&](const Combination& c) {
    for (const auto& [q, coefficient] : c.terms) {
      if (removed[q]) return true;
    }
    return false;
  };
  for (net::PlaceId p = 0; p < net.place_count(); ++p) {
    if (!removable[p]) continue;
    std::vector<Combination> candidates;
    for (const net::PlaceId q : same_row[rows.change[p]]) {
      if (q == p) continue;
      Combination c;
      c.terms[q] = 1;
      c.constant = static_cast<std::int64_t>(net.initial[p]) - static_cast<std::int64_t>(net.initial[q]);
      candidates.push_back(std::move(c));
    }
    for (const auto& y1 : invariants) {
      if (y1.weight[p] == 0) continue;
      if (const auto y2 = cover(y1, invariants, p)) {
        if (auto c = difference(y1, *y2, net, p)) candidates.push_back(std::move(*c));
      }
      for (const auto& y2 : invariants) {
        if (y2.weight[p] != 0 || pairs_left == 0) continue;
        --pairs_left;
        if (auto c = difference(y1, y2, net, p)) candidates.push_back(std::move(*c));
      }
    }
    for (const auto& c : candidates) {
      if (uses_removed(c) || !never_holds_back(net, rows, p, c)) continue;
      removed[p] = true;
      ImplicitPlace found;
      found.place = net.place_ids[p];
      for (const auto& [q, coefficient] : c.terms) found.terms.emplace_back(net.place_ids[q], coefficient);
      found.constant = c.constant;
      found.divisor = c.divisor;
      out.push_back(std::move(found));
      break;
    }
  }
  return out;
}

}  // namespace cellnet::analysis
