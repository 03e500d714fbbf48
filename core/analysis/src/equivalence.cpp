// SPDX-License-Identifier: Apache-2.0
// Does a composition of per-controller nets behave like the net it was split from? Both reachability
// graphs are explored; the composition's quiescent markings (no handshake under way) must project onto
// exactly the original's markings, and every handshake must be able to finish.
#include <nlohmann/json.hpp>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "cellnet/analysis/composition.hpp"
#include "cellnet/analysis/quiescence_search.hpp"
#include "cellnet/analysis/report.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/analysis/equivalence.hpp"

namespace cellnet::analysis {
namespace {

constexpr std::size_t MAX_LISTED = 10;

/// The counts of the chosen places, as a hashable string.
std::string project(const std::vector<std::uint32_t>& m, const std::vector<net::PlaceId>& places) {
  std::string key(places.size() * sizeof(std::uint32_t), '\0');
  for (std::size_t i = 0; i < places.size(); ++i) std::memcpy(key.data() + i * 4, &m[places[i]], 4);
  return key;
}

WitnessedMarking witnessed(const net::CompiledNet& net, const StateSpace& space, StateId s) {
  std::vector<std::uint32_t> m;
  space.marking(s, m);
  WitnessedMarking w;
  for (std::size_t p = 0; p < m.size(); ++p) {
    if (m[p] != 0) w.marking[net.place_ids[p]] = m[p];
  }
  for (auto t : space.witness(s)) w.witness.push_back(net.transition_ids[t]);
  return w;
}

/// The places both nets have, and the composition's own (auxiliary) ones.
struct SharedPlaces {
  std::vector<net::PlaceId> in_original;  // shared places, by their index in each net, in the original's order
  std::vector<net::PlaceId> in_composed;
  std::vector<net::PlaceId> auxiliary;
};

SharedPlaces shared_places(const net::CompiledNet& original, const net::CompiledNet& composed, EquivalenceReport& r) {
  SharedPlaces out;
  for (net::PlaceId p = 0; p < original.place_count(); ++p) {
    const auto q = composed.find_place(original.place_ids[p]);
    if (q < 0) {
      r.missing_places.push_back(original.place_ids[p]);
      continue;
    }
    out.in_original.push_back(p);
    out.in_composed.push_back(static_cast<net::PlaceId>(q));
  }
  for (net::PlaceId q = 0; q < composed.place_count(); ++q) {
    if (original.find_place(composed.place_ids[q]) >= 0) continue;
    out.auxiliary.push_back(q);
    r.auxiliary.push_back(composed.place_ids[q]);
  }
  return out;
}

/// Compares the two spaces: the composition's is the full graph or the reduced one of quiescence_search.hpp,
/// which keep the same quiescent markings and the same answer to whether one cannot finish.
void compare(const net::CompiledNet& original, const StateSpace& before, const net::CompiledNet& composed,
             const StateSpace& after, const SharedPlaces& shared, EquivalenceReport& r) {
  const auto& in_original = shared.in_original;
  const auto& in_composed = shared.in_composed;
  const auto& auxiliary = shared.auxiliary;
  r.original_states = before.state_count();
  r.composed_states = after.state_count();

  std::vector<std::uint32_t> m;
  std::unordered_map<std::string, StateId> original_markings;
  for (StateId s = 0; s < before.state_count(); ++s) {
    before.marking(s, m);
    original_markings.emplace(project(m, in_original), s);
  }
  const auto n = static_cast<StateId>(after.state_count());
  std::vector<bool> quiescent(n, false);
  std::unordered_set<std::string> reached;
  for (StateId s = 0; s < n; ++s) {
    after.marking(s, m);
    bool calm = true;
    for (auto q : auxiliary) calm = calm && m[q] == 0;
    if (!calm) continue;
    quiescent[s] = true;
    ++r.quiescent_states;
    std::string key = project(m, in_composed);
    if (original_markings.count(key) == 0) {
      ++r.extra_count;
      if (r.extra.size() < MAX_LISTED) r.extra.push_back(witnessed(composed, after, s));
    }
    reached.insert(std::move(key));
  }
  for (StateId s = 0; s < before.state_count(); ++s) {
    before.marking(s, m);
    if (reached.count(project(m, in_original)) != 0) continue;
    ++r.missing_count;
    if (r.missing.size() < MAX_LISTED) r.missing.push_back(witnessed(original, before, s));
  }

  // Backwards from the quiescent markings over the reversed arcs: what is never reached can never finish.
  const bool whole = !before.partial() && !after.partial();
  if (whole) {
    std::vector<std::uint64_t> in_begin(std::size_t{n} + 1, 0);
    for (StateId s = 0; s < n; ++s) {
      for (auto e = after.edge_begin(s); e < after.edge_begin(s + 1); ++e) ++in_begin[after.edge_target(e) + 1];
    }
    for (StateId s = 0; s < n; ++s) in_begin[s + 1] += in_begin[s];
    std::vector<StateId> sources(in_begin[n]);
    std::vector<std::uint64_t> fill(in_begin.begin(), in_begin.end() - 1);
    for (StateId s = 0; s < n; ++s) {
      for (auto e = after.edge_begin(s); e < after.edge_begin(s + 1); ++e) sources[fill[after.edge_target(e)]++] = s;
    }
    std::vector<bool> can_finish = quiescent;
    std::vector<StateId> queue;
    for (StateId s = 0; s < n; ++s) {
      if (quiescent[s]) queue.push_back(s);
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const StateId s = queue[head];
      for (auto i = in_begin[s]; i < in_begin[s + 1]; ++i) {
        if (!can_finish[sources[i]]) {
          can_finish[sources[i]] = true;
          queue.push_back(sources[i]);
        }
      }
    }
    for (StateId s = 0; s < n; ++s) {
      if (can_finish[s]) continue;
      ++r.stuck_count;
      if (r.stuck.size() < MAX_LISTED) r.stuck.push_back(witnessed(composed, after, s));
    }
    r.equivalent = r.missing_count == 0 && r.extra_count == 0 && r.stuck_count == 0;
  }
}

}  // namespace

EquivalenceReport check_equivalence(const net::CompiledNet& original, const net::CompiledNet& composed,
                                    const EquivalenceOptions& limits, const EquivalenceProgress& progress) {
  EquivalenceReport r;
  const SharedPlaces shared = shared_places(original, composed, r);
  ExploreOptions options;
  options.max_states = limits.max_states;
  options.max_memory = limits.max_memory;
  options.deadline = limits.deadline;
  options.interrupt = limits.interrupt;
  options.keep_parents = true;
  // Each phase is announced as it begins (a small net never reaches the explorer's first progress tick).
  const auto phase = [&](std::string_view name) {
    if (!progress) return;
    progress(name, 0);
    options.progress = [&progress, name](std::uint64_t states, std::uint64_t, std::size_t) { progress(name, states); };
  };
  const auto stopped = [&r](const StateSpace& space) {
    if (!space.partial() || r.partial) return;
    r.partial = true;
    r.partial_reason = space.unbounded() ? StopReason::UNBOUNDED : space.stop_reason();
  };
  phase("original");
  const StateSpace before = StateSpace::explore(original, options);
  stopped(before);
  r.reduced = limits.reduced;
  if (before.partial()) {
    // Nothing to compare against: the composition is not searched.
    r.original_states = before.state_count();
    return r;
  }
  phase("composed");
  StateSpace after;
  if (limits.reduced) {
    after = explore_toward_quiescence(composed, shared.auxiliary, options);
  } else {
    options.keep_graph = true;
    after = StateSpace::explore(composed, options);
  }
  stopped(after);
  if (progress) progress("comparing", after.state_count());
  compare(original, before, composed, after, shared, r);
  return r;
}

namespace {

using Json = nlohmann::ordered_json;

Json markings_json(const std::vector<WitnessedMarking>& list) {
  Json out = Json::array();
  for (const auto& w : list) {
    Json j;
    j["marking"] = Json::object();
    for (const auto& [p, k] : w.marking) j["marking"][p] = k;
    j["witness"] = w.witness;
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

std::string to_json(const EquivalenceReport& r) {
  Json j;
  j["equivalent"] = r.equivalent ? Json(*r.equivalent) : Json(nullptr);
  j["partial"] = r.partial;
  j["partial_reason"] = r.partial ? Json(to_string(r.partial_reason)) : Json(nullptr);
  j["original_states"] = r.original_states;
  j["composed_states"] = r.composed_states;
  j["quiescent_states"] = r.quiescent_states;
  j["reduced"] = r.reduced;
  j["auxiliary"] = r.auxiliary;
  j["missing_places"] = r.missing_places;
  j["missing_count"] = r.missing_count;
  j["missing"] = markings_json(r.missing);
  j["extra_count"] = r.extra_count;
  j["extra"] = markings_json(r.extra);
  j["stuck_count"] = r.stuck_count;
  j["stuck"] = markings_json(r.stuck);
  return j.dump();
}

std::string to_text(const EquivalenceReport& r) {
  std::ostringstream out;
  out << "composition: " << r.composed_states << (r.reduced ? " states stored (stubborn sets), " : " states (")
      << r.quiescent_states << " with no handshake under way" << (r.reduced ? ", " : "), ")
      << "original: " << r.original_states << " states\n";
  if (!r.missing_places.empty()) {
    out << "  compared without " << r.missing_places.size() << " place(s) the composition lacks:";
    for (const auto& p : r.missing_places) out << " " << p;
    out << "\n";
  }
  if (!r.equivalent) {
    out << "equivalent: unknown (partial: " << reason_text(r.partial_reason) << ")\n";
    return out.str();
  }
  out << "equivalent: " << (*r.equivalent ? "yes" : "no") << "\n";
  auto show = [&](const char* what, std::uint64_t count, const std::vector<WitnessedMarking>& list) {
    if (count == 0) return;
    out << "  " << count << " " << what << "\n";
    for (const auto& w : list) {
      out << "    {";
      bool first = true;
      for (const auto& [p, k] : w.marking) {
        out << (first ? "" : ", ") << p << (k > 1 ? "=" + std::to_string(k) : "");
        first = false;
      }
      out << "} after:";
      for (const auto& t : w.witness) out << " " << t;
      out << "\n";
    }
  };
  show("original marking(s) the composition never reaches", r.missing_count, r.missing);
  show("marking(s) of the composition the original never reaches", r.extra_count, r.extra);
  show("marking(s) of the composition from which no handshake can finish", r.stuck_count, r.stuck);
  return out.str();
}

}  // namespace cellnet::analysis
