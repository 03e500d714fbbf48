// SPDX-License-Identifier: Apache-2.0
// Renders an AnalysisReport as the JSON object of issue 3 or as text for a person.
#include <nlohmann/json.hpp>
#include <sstream>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/report.hpp"
#include "cellnet/analysis/structural.hpp"

namespace cellnet::analysis {
namespace {

using Json = nlohmann::ordered_json;

/// Each implicit place with the combination that gives its tokens back: {place, terms: {PLACE: c}, constant,
/// divisor}.
Json implicit_places_json(const std::vector<ImplicitPlace>& places) {
  Json out = Json::array();
  for (const auto& p : places) {
    Json terms = Json::object();
    for (const auto& [q, c] : p.terms) terms[q] = c;
    out.push_back({{"place", p.place}, {"terms", terms}, {"constant", p.constant}, {"divisor", p.divisor}});
  }
  return out;
}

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

bool asked(const AnalysisReport& r, std::uint32_t bits) { return (r.questions & bits) != 0; }

/// The asked questions' names, as `--only` spells them.
Json asked_json(const AnalysisReport& r) {
  Json list = Json::array();
  for (const auto& name : question_names()) {
    if (asked(r, parse_question(name))) list.push_back(name);
  }
  return list;
}

std::string sequence_text(const std::vector<std::string>& witness) {
  std::string out = "[";
  for (const auto& t : witness) out += " " + t;
  return out + " ]";
}

std::string marking_text(const std::map<std::string, std::uint32_t>& marking) {
  std::string out = "{";
  for (const auto& [p, k] : marking) out += " " + p + (k > 1 ? "=" + std::to_string(k) : "");
  return out + " }";
}

}  // namespace

std::string reason_text(StopReason reason) {
  switch (reason) {
    case StopReason::MAX_STATES:
      return "--max-states reached";
    case StopReason::MAX_MEMORY:
      return "--max-memory reached";
    case StopReason::TIME_LIMIT:
      return "--time-limit reached";
    case StopReason::INTERRUPTED:
      return "interrupted";
    case StopReason::ANSWERED:
      return "every question asked was answered";
    case StopReason::STATE_NUMBERS:
      return "the store holds at most 2^32 - 3 states";
    case StopReason::UNBOUNDED:
      return "the net is unbounded";
    case StopReason::NONE:
      break;
  }
  return "the search stopped before the whole graph";
}

std::string to_json(const AnalysisReport& r) {
  Json j;
  j["net"] = r.net;
  j["semantics"] = to_string(r.semantics);
  j["states"] = r.states;
  j["edges"] = r.edges;
  j["reductions"] = r.reductions;
  if (r.removed) {
    j["removed"] = {{"dead_transitions", r.removed->dead_transitions},
                    {"places", r.removed->places},
                    {"pre_agglomerated", r.removed->pre_agglomerated.size()},
                    {"pre_agglomerated_places", r.removed->pre_agglomerated},
                    {"implicit_places", implicit_places_json(r.removed->implicit_places)},
                    {"transitions_before", r.removed->transitions_before},
                    {"transitions_after", r.removed->transitions_after}};
  } else {
    j["removed"] = nullptr;
  }
  j["max_tokens_per_place"] = Json::object();
  for (const auto& [p, k] : r.max_tokens_per_place) j["max_tokens_per_place"][p] = k;
  j["max_tokens_per_marking"] = r.max_tokens_per_marking;
  j["safe"] = optional_json(r.safe);
  j["partial"] = r.partial;
  j["partial_reason"] = r.partial ? Json(to_string(r.partial_reason)) : Json(nullptr);
  j["asked"] = asked_json(r);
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
  j["contact_free"] = optional_json(r.contact_free);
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
  j["properties"] = Json::array();
  for (const auto& p : r.properties) {
    Json pj;
    pj["name"] = p.name;
    pj["kind"] = net::to_string(p.kind);
    pj["holds"] = optional_json(p.holds);
    pj["witness"] = p.witness ? Json(p.witness->witness) : Json(nullptr);
    pj["marking"] = Json::object();
    if (p.witness) {
      for (const auto& [place, k] : p.witness->marking) pj["marking"][place] = k;
    } else {
      pj["marking"] = nullptr;
    }
    j["properties"].push_back(std::move(pj));
  }
  if (!r.bounds.empty()) {
    j["bounds"] = Json::array();
    for (const auto& b : r.bounds) {
      Json bj;
      bj["name"] = b.name;
      bj["bound"] = optional_json(b.value);
      bj["at_least"] = b.at_least;
      j["bounds"].push_back(std::move(bj));
    }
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
  out << r.net << " (" << to_string(r.semantics) << "): ";
  if ((r.questions & ~question::STRUCTURE) == 0) {
    out << "structure only, no state search\n";
  } else {
    out << r.states << " states, " << r.edges << " edges";
    for (const auto& reduction : r.reductions) out << " (reduced by " << reduction << ")";
    if (r.partial) out << " (partial: " << reason_text(r.partial_reason) << ")";
    out << "\n";
    if (r.removed) {
      out << "  structural reduction: " << r.removed->places.size() << " places agglomerated, "
          << r.removed->pre_agglomerated.size() << " pre-agglomerated, "
          << r.removed->implicit_places.size() << " implicit places removed, " << r.removed->dead_transitions.size() << " dead transitions removed (" << r.removed->transitions_before
          << " -> " << r.removed->transitions_after << " transitions)\n";
    }
  }
  if (r.unbounded) {
    out << "  unbounded: places";
    for (const auto& p : r.unbounded->places) out << ' ' << p;
    out << " grow; after " << sequence_text(r.unbounded->prefix) << " repeat " << sequence_text(r.unbounded->pump)
        << "\n";
  }
  if (asked(r, question::SAFE)) {
    out << "  safe: " << verdict(r.safe) << " (at most " << r.max_tokens_per_marking << " tokens in a marking)\n";
  }
  if (asked(r, question::DEADLOCK)) {
    out << "  deadlock: " << verdict(r.deadlock) << " (" << r.deadlock_count << " dead markings"
        << (r.partial && r.deadlock_count > 0 ? " found" : "") << ")\n";
    for (const auto& d : r.deadlocks) {
      out << "    dead marking " << marking_text(d.marking) << " after " << sequence_text(d.witness);
      if (!d.waits_on.empty()) {
        out << " waits on";
        for (const auto& g : d.waits_on) out << ' ' << g;
      }
      out << "\n";
    }
  }
  if (asked(r, question::LIVE)) out << "  live: " << verdict(r.live) << "\n";
  if (asked(r, question::QUASI_LIVE)) {
    out << "  quasi-live: " << verdict(r.quasi_live);
    if (r.dead_transitions && !r.dead_transitions->empty()) {
      out << " (dead:";
      for (const auto& t : *r.dead_transitions) out << ' ' << t;
      out << ")";
    }
    out << "\n";
  }
  if (asked(r, question::REVERSIBLE)) out << "  reversible: " << verdict(r.reversible) << "\n";
  if (asked(r, question::STABLE)) out << "  stable marking: " << verdict(r.stable_marking) << "\n";
  if (asked(r, question::CONTACT) && r.semantics == net::Semantics::CE) {
    out << "  contact: " << r.contact_count << " situations\n";
    for (const auto& c : r.contact) {
      out << "    " << c.transition << " blocked by full";
      for (const auto& p : c.full_places) out << ' ' << p;
      out << " after " << sequence_text(c.witness) << "\n";
    }
  }
  if (asked(r, question::CONFLICTS)) {
    std::size_t behavioural = 0;
    for (const auto& c : r.conflicts) behavioural += c.behavioural.value_or(false) ? 1 : 0;
    out << "  conflicts: " << r.conflicts.size() << " structural, " << behavioural << " behavioural\n";
  }
  for (const auto& p : r.properties) {
    out << "  property " << p.name << " (" << net::to_string(p.kind) << "): ";
    if (!p.holds) {
      out << "unknown (partial search)\n";
      continue;
    }
    out << (*p.holds ? "holds" : "does not hold");
    if (p.witness) {
      out << (p.kind == net::PropertyKind::REACHABLE ? "; reached at " : "; broken at ") << marking_text(p.witness->marking)
          << " after " << sequence_text(p.witness->witness);
    }
    out << "\n";
  }
  if (!asked(r, question::STRUCTURE)) return out.str();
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
