// Renders an AnalysisReport as the JSON object of issue 3 or as text for a person.
#include <nlohmann/json.hpp>
#include <sstream>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/report.hpp"
#include "cellnet/analysis/structural.hpp"

namespace cellnet::analysis {
namespace {

using Json = nlohmann::ordered_json;

template <typename T>
Json optional_json(const std::optional<T>& v) {
  return v ? Json(*v) : Json(nullptr);
}

Json marking_json(const WitnessedMarking& w) {
  Json j;
  j["marking"] = Json::object();
  for (const auto& [p, k] : w.marking) j["marking"][p] = k;
  j["witness"] = w.witness;
  return j;
}

Json invariants_json(const InvariantSet& set, bool with_tokens) {
  Json list = Json::array();
  for (const auto& inv : set.invariants) {
    Json j;
    j["weights"] = Json::object();
    for (const auto& [id, w] : inv.weights) j["weights"][id] = w;
    if (with_tokens) j["tokens"] = inv.tokens;
    list.push_back(std::move(j));
  }
  return list;
}

const char* verdict(const std::optional<bool>& v) {
  if (!v) return "unknown (partial search)";
  return *v ? "yes" : "no";
}

}  // namespace

std::string to_json(const AnalysisReport& r) {
  Json j;
  j["net"] = r.net;
  j["semantics"] = to_string(r.semantics);
  j["states"] = r.states;
  j["edges"] = r.edges;
  j["max_tokens_per_place"] = Json::object();
  for (const auto& [p, k] : r.max_tokens_per_place) j["max_tokens_per_place"][p] = k;
  j["max_tokens_per_marking"] = r.max_tokens_per_marking;
  j["safe"] = optional_json(r.safe);
  j["partial"] = r.partial;
  if (r.unbounded) {
    j["unbounded"] = {{"places", r.unbounded->places}, {"prefix", r.unbounded->prefix}, {"pump", r.unbounded->pump}};
  } else {
    j["unbounded"] = nullptr;
  }
  j["deadlock"] = optional_json(r.deadlock);
  j["deadlock_count"] = r.deadlock_count;
  j["deadlocks"] = Json::array();
  for (const auto& d : r.deadlocks) {
    Json dj = marking_json(d);
    dj["waits_on"] = d.waits_on;
    j["deadlocks"].push_back(std::move(dj));
  }
  j["live"] = optional_json(r.live);
  j["quasi_live"] = optional_json(r.quasi_live);
  j["dead_transitions"] = optional_json(r.dead_transitions);
  j["reversible"] = optional_json(r.reversible);
  j["stable_marking"] = optional_json(r.stable_marking);
  j["contact"] = Json::array();
  for (const auto& c : r.contact) {
    Json cj = marking_json(c);
    cj["transition"] = c.transition;
    cj["full_places"] = c.full_places;
    j["contact"].push_back(std::move(cj));
  }
  j["contact_count"] = r.contact_count;
  j["conflicts"] = Json::array();
  for (const auto& c : r.conflicts) {
    Json cj;
    cj["place"] = c.place;
    cj["transitions"] = c.transitions;
    cj["behavioural"] = optional_json(c.behavioural);
    if (c.witness) {
      Json w = marking_json(*c.witness);
      w["enabled"] = c.enabled_together;
      cj["witness"] = std::move(w);
    } else {
      cj["witness"] = nullptr;
    }
    j["conflicts"].push_back(std::move(cj));
  }
  j["token_free_loops"] = r.token_free_loops;
  j["p_invariants"] = invariants_json(r.p_invariants, true);
  j["p_invariants_complete"] = r.p_invariants.complete;
  j["t_invariants"] = invariants_json(r.t_invariants, false);
  j["t_invariants_complete"] = r.t_invariants.complete;
  j["mutex"] = Json::array();
  for (const auto& m : r.mutex) {
    Json mj;
    mj["place"] = m.place;
    mj["proved"] = m.proved;
    mj["excluded"] = m.excluded;
    mj["invariant"] = m.invariant >= 0 ? Json(m.invariant) : Json(nullptr);
    j["mutex"].push_back(std::move(mj));
  }
  return j.dump(2) + "\n";
}

std::string to_text(const AnalysisReport& r) {
  std::ostringstream out;
  out << r.net << " (" << to_string(r.semantics) << "): " << r.states << " states, " << r.edges << " edges";
  if (r.partial) out << " (partial: the search stopped before the whole graph)";
  out << "\n";
  if (r.unbounded) {
    out << "  unbounded: places";
    for (const auto& p : r.unbounded->places) out << ' ' << p;
    out << " grow; after [";
    for (const auto& t : r.unbounded->prefix) out << ' ' << t;
    out << " ] repeat [";
    for (const auto& t : r.unbounded->pump) out << ' ' << t;
    out << " ]\n";
  }
  out << "  safe: " << verdict(r.safe) << " (at most " << r.max_tokens_per_marking << " tokens in a marking)\n";
  out << "  deadlock: " << verdict(r.deadlock) << " (" << r.deadlock_count << " dead markings)\n";
  for (const auto& d : r.deadlocks) {
    out << "    dead marking {";
    for (const auto& [p, k] : d.marking) out << ' ' << p << (k > 1 ? "=" + std::to_string(k) : "");
    out << " } after [";
    for (const auto& t : d.witness) out << ' ' << t;
    out << " ]";
    if (!d.waits_on.empty()) {
      out << " waits on";
      for (const auto& g : d.waits_on) out << ' ' << g;
    }
    out << "\n";
  }
  out << "  live: " << verdict(r.live) << "\n";
  out << "  quasi-live: " << verdict(r.quasi_live);
  if (r.dead_transitions && !r.dead_transitions->empty()) {
    out << " (dead:";
    for (const auto& t : *r.dead_transitions) out << ' ' << t;
    out << ")";
  }
  out << "\n";
  out << "  reversible: " << verdict(r.reversible) << "\n";
  out << "  stable marking: " << verdict(r.stable_marking) << "\n";
  if (r.semantics == net::Semantics::CE) {
    out << "  contact: " << r.contact_count << " situations\n";
    for (const auto& c : r.contact) {
      out << "    " << c.transition << " blocked by full";
      for (const auto& p : c.full_places) out << ' ' << p;
      out << " after [";
      for (const auto& t : c.witness) out << ' ' << t;
      out << " ]\n";
    }
  }
  std::size_t behavioural = 0;
  for (const auto& c : r.conflicts) behavioural += c.behavioural.value_or(false) ? 1 : 0;
  out << "  conflicts: " << r.conflicts.size() << " structural, " << behavioural << " behavioural\n";
  out << "  token-free loops: " << r.token_free_loops.size() << "\n";
  for (const auto& loop : r.token_free_loops) {
    out << "   ";
    for (const auto& p : loop) out << ' ' << p;
    out << "\n";
  }
  out << "  p-invariants: " << r.p_invariants.invariants.size() << (r.p_invariants.complete ? "" : " (stopped)")
      << ", t-invariants: " << r.t_invariants.invariants.size() << (r.t_invariants.complete ? "" : " (stopped)")
      << "\n";
  for (const auto& m : r.mutex) {
    out << "  mutex " << m.place << ": " << (m.proved ? "mutual exclusion proved by a p-invariant" : "not proved")
        << "\n";
  }
  return out.str();
}

}  // namespace cellnet::analysis
