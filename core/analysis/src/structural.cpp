// SPDX-License-Identifier: Apache-2.0
// Structural analysis on the incidence matrix: Farkas invariants and token-free loops (paper Fig. 9).
#include <algorithm>
#include <cstdlib>
#include <numeric>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/structural.hpp"
#include "scc.hpp"

namespace cellnet::analysis {
namespace {

/// Rows of the Farkas tableau: the remaining matrix part and the combination of original rows.
struct FarkasRow {
  std::vector<std::int64_t> c;  // incidence part, one entry per column
  std::vector<std::int64_t> y;  // coefficients of the original rows
  std::vector<std::uint64_t> support;
};

constexpr std::size_t MAX_ROWS = 3000;                ///< tableau rows beyond this: stop, say incomplete
constexpr std::int64_t MAX_COEFFICIENT = 1LL << 40;   ///< coefficients beyond this: stop, say incomplete
constexpr std::uint64_t MAX_WORK = 400'000'000;       ///< elementary steps before giving up

void make_support(FarkasRow& r) {
  r.support.assign((r.y.size() + 63) / 64, 0);
  for (std::size_t i = 0; i < r.y.size(); ++i) {
    if (r.y[i] != 0) r.support[i / 64] |= 1ULL << (i % 64);
  }
}

bool subset(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if ((a[k] & ~b[k]) != 0) return false;
  }
  return true;
}

/// Divides a row by the gcd of its entries.
void normalise(FarkasRow& r) {
  std::int64_t g = 0;
  for (auto v : r.y) g = std::gcd(g, std::abs(v));
  for (auto v : r.c) g = std::gcd(g, std::abs(v));
  if (g > 1) {
    for (auto& v : r.y) v /= g;
    for (auto& v : r.c) v /= g;
  }
}

/// Minimal semi-positive y with y * M = 0, M given as rows (one per variable) of `columns` entries.
std::pair<std::vector<std::vector<std::int64_t>>, bool> farkas(const std::vector<std::vector<std::int64_t>>& m,
                                                              std::size_t columns, std::size_t limit) {
  const std::size_t n = m.size();
  std::vector<FarkasRow> rows;
  rows.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    FarkasRow r;
    r.c = m[i];
    r.y.assign(n, 0);
    r.y[i] = 1;
    make_support(r);
    rows.push_back(std::move(r));
  }
  bool complete = true;
  std::uint64_t work = 0;
  std::vector<bool> done(columns, false);
  for (std::size_t step = 0; step < columns && complete; ++step) {
    // Eliminate the column that creates the fewest new rows.
    std::size_t best = columns;
    std::uint64_t best_cost = UINT64_MAX;
    for (std::size_t j = 0; j < columns; ++j) {
      if (done[j]) continue;
      std::uint64_t pos = 0;
      std::uint64_t neg = 0;
      for (const auto& r : rows) {
        pos += r.c[j] > 0 ? 1 : 0;
        neg += r.c[j] < 0 ? 1 : 0;
      }
      const std::uint64_t cost = pos * neg;
      if (cost < best_cost || best == columns) {
        best_cost = cost;
        best = j;
      }
    }
    work += rows.size() * columns;
    const std::size_t j = best;
    done[j] = true;
    std::vector<FarkasRow> next;
    std::vector<const FarkasRow*> pos;
    std::vector<const FarkasRow*> neg;
    for (auto& r : rows) {
      if (r.c[j] == 0) {
        next.push_back(std::move(r));
      } else if (r.c[j] > 0) {
        pos.push_back(&r);
      } else {
        neg.push_back(&r);
      }
    }
    const std::size_t kept = next.size();
    for (const FarkasRow* a : pos) {
      for (const FarkasRow* b : neg) {
        work += n + columns;
        if (work > MAX_WORK) {
          complete = false;
          break;
        }
        // A combination whose support contains another row's support is not minimal: skip it early.
        std::vector<std::uint64_t> sup(a->support.size());
        for (std::size_t k = 0; k < sup.size(); ++k) sup[k] = a->support[k] | b->support[k];
        bool dominated = false;
        for (std::size_t k = 0; k < next.size() && !dominated; ++k) {
          dominated = subset(next[k].support, sup);
        }
        work += next.size() * sup.size();
        if (dominated) continue;
        const std::int64_t fa = -b->c[j];
        const std::int64_t fb = a->c[j];
        FarkasRow r;
        r.c.resize(columns);
        r.y.resize(n);
        bool overflow = false;
        for (std::size_t k = 0; k < columns; ++k) {
          r.c[k] = fa * a->c[k] + fb * b->c[k];
          overflow = overflow || std::abs(r.c[k]) > MAX_COEFFICIENT;
        }
        for (std::size_t k = 0; k < n; ++k) {
          r.y[k] = fa * a->y[k] + fb * b->y[k];
          overflow = overflow || std::abs(r.y[k]) > MAX_COEFFICIENT;
        }
        if (overflow) {
          complete = false;
          break;
        }
        normalise(r);
        r.support = std::move(sup);
        // A new row may make earlier new rows non-minimal.
        std::size_t w = kept;
        for (std::size_t k = kept; k < next.size(); ++k) {
          if (subset(r.support, next[k].support)) continue;
          if (w != k) next[w] = std::move(next[k]);
          ++w;
        }
        next.resize(w);
        next.push_back(std::move(r));
        if (next.size() > MAX_ROWS) {
          complete = false;
          break;
        }
      }
      if (!complete) break;
    }
    rows = std::move(next);
  }
  std::vector<std::vector<std::int64_t>> out;
  if (!complete) {
    // Rows already free of every column are invariants even when the elimination stopped early.
    for (const auto& r : rows) {
      if (std::all_of(r.c.begin(), r.c.end(), [](std::int64_t v) { return v == 0; })) out.push_back(r.y);
    }
  } else {
    for (const auto& r : rows) out.push_back(r.y);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a > b; });
  if (out.size() > limit) {
    out.resize(limit);
    complete = false;
  }
  return {out, complete};
}

std::vector<std::vector<std::int64_t>> incidence(const net::CompiledNet& net) {
  std::vector<std::vector<std::int64_t>> c(net.place_count(), std::vector<std::int64_t>(net.transition_count(), 0));
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto& a : net.inputs[t]) c[a.place][t] -= a.weight;
    for (const auto& a : net.outputs[t]) c[a.place][t] += a.weight;
  }
  return c;
}

}  // namespace

InvariantSet p_invariants(const net::CompiledNet& net, std::size_t limit) {
  auto [ys, complete] = farkas(incidence(net), net.transition_count(), limit);
  InvariantSet out;
  out.complete = complete;
  for (const auto& y : ys) {
    Invariant inv;
    for (std::size_t p = 0; p < y.size(); ++p) {
      if (y[p] == 0) continue;
      inv.weights[net.place_ids[p]] = y[p];
      inv.tokens += y[p] * net.initial[p];
    }
    out.invariants.push_back(std::move(inv));
  }
  return out;
}

InvariantSet t_invariants(const net::CompiledNet& net, std::size_t limit) {
  auto c = incidence(net);
  std::vector<std::vector<std::int64_t>> ct(net.transition_count(), std::vector<std::int64_t>(net.place_count(), 0));
  for (std::size_t p = 0; p < c.size(); ++p) {
    for (std::size_t t = 0; t < c[p].size(); ++t) ct[t][p] = c[p][t];
  }
  auto [xs, complete] = farkas(ct, net.place_count(), limit);
  InvariantSet out;
  out.complete = complete;
  for (const auto& x : xs) {
    Invariant inv;
    for (std::size_t t = 0; t < x.size(); ++t) {
      if (x[t] != 0) inv.weights[net.transition_ids[t]] = x[t];
    }
    out.invariants.push_back(std::move(inv));
  }
  return out;
}

std::vector<std::vector<std::string>> token_free_loops(const net::CompiledNet& net) {
  const std::size_t np = net.place_count();
  const std::size_t nt = net.transition_count();
  // The largest siphon inside the initially empty places: every transition that could put a token into it
  // needs a token from it first, so it stays empty for ever.
  std::vector<bool> in_siphon(np);
  for (std::size_t p = 0; p < np; ++p) in_siphon[p] = net.initial[p] == 0;
  auto needs_siphon = [&](net::TransitionId t) {
    for (const auto& a : net.inputs[t]) {
      if (in_siphon[a.place]) return true;
    }
    for (const auto& a : net.reads[t]) {
      if (in_siphon[a.place]) return true;
    }
    for (const auto& g : net.permissive[t]) {
      if (g.kind == net::GateKind::PLACE && in_siphon[g.index]) return true;
    }
    return false;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (net::TransitionId t = 0; t < nt; ++t) {
      if (needs_siphon(t)) continue;
      for (const auto& a : net.outputs[t]) {
        if (in_siphon[a.place]) {
          in_siphon[a.place] = false;
          changed = true;
        }
      }
    }
  }
  // Place graph p -> q when a transition consumes or reads p and produces q, both in the siphon.
  std::vector<std::vector<std::uint32_t>> succ(np);
  for (net::TransitionId t = 0; t < nt; ++t) {
    for (const auto* from : {&net.inputs[t], &net.reads[t]}) {
      for (const auto& a : *from) {
        if (!in_siphon[a.place]) continue;
        for (const auto& b : net.outputs[t]) {
          if (in_siphon[b.place]) succ[a.place].push_back(b.place);
        }
      }
    }
  }
  auto comps = detail::strongly_connected(
      static_cast<std::uint32_t>(np), [&](std::uint32_t v) { return succ[v].size(); },
      [&](std::uint32_t v, std::uint64_t i) { return succ[v][i]; });
  std::vector<std::vector<std::string>> out;
  for (std::size_t c = 0; c < comps.count(); ++c) {
    const auto first = comps.begin[c];
    const auto last = comps.begin[c + 1];
    const std::uint32_t v = comps.members[first];
    if (!in_siphon[v]) continue;
    const bool self_loop = std::find(succ[v].begin(), succ[v].end(), v) != succ[v].end();
    if (last - first < 2 && !self_loop) continue;
    std::vector<std::uint32_t> members(comps.members.begin() + static_cast<std::ptrdiff_t>(first),
                                       comps.members.begin() + static_cast<std::ptrdiff_t>(last));
    std::sort(members.begin(), members.end());
    std::vector<std::string> loop;
    for (auto p : members) loop.push_back(net.place_ids[p]);
    out.push_back(std::move(loop));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace cellnet::analysis
