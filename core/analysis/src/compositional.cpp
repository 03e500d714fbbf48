// SPDX-License-Identifier: Apache-2.0
// The abstract net (macro places kept as places) and the blocks analysed apart. Why the conclusion carries
// over: a proper block started at its entry runs on its own to its one exit marking, whatever the rest of the
// net does, so every run of the expanded net is a run of the abstract net with each block's inner steps
// interleaved, and every abstract run can be played in the expanded net by running each block as soon as it
// is entered. A marking of the expanded net is dead only with every block at rest (empty or at its exit),
// which is a dead abstract marking; safeness and liveness follow the same way.
#include "cellnet/analysis/compositional.hpp"

#include <algorithm>
#include <initializer_list>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/gate.hpp"

namespace cellnet::analysis {
namespace {

const RefinementCheck* block_of(const std::vector<RefinementCheck>& blocks, const std::string& macro) {
  const auto it = std::find_if(blocks.begin(), blocks.end(), [&](const RefinementCheck& c) { return c.macro == macro; });
  return it == blocks.end() ? nullptr : &*it;
}

std::string at(const base::SourceLocation& where) {
  return where.file + ":" + std::to_string(where.line) + ": ";
}

/// Why the abstract net does not meet a block only at its entry and exit ("" when it does).
std::string boundary_problem(const net::Net& net, const std::string& macro) {
  for (const auto& t : net.transitions) {
    for (const auto* gates : {&t.permissive, &t.inhibitive}) {
      for (const auto& g : *gates) {
        const auto parsed = net::parse_gate(g.text);
        if (parsed && parsed->kind == net::GateKind::PLACE && parsed->name.rfind(macro + "/", 0) == 0) {
          return at(g.where) + "transition '" + t.id + "' reads " + g.text + " inside macro place '" + macro +
                 "': the compositional analysis needs blocks that meet the rest of the net only at their entry "
                 "and exit";
        }
      }
    }
    for (const auto* arcs : {&t.inputs, &t.outputs}) {
      for (const auto& a : *arcs) {
        if (a.place == macro && a.weight != 1) {
          return at(a.where) + "the arc of '" + t.id + "' to macro place '" + macro + "' has weight " +
                 std::to_string(a.weight) + ": a block is checked with one token";
        }
      }
    }
    for (const auto& a : t.reads) {
      if (a.place == macro) return at(a.where) + "transition '" + t.id + "' reads macro place '" + macro + "'";
    }
  }
  return "";
}

/// Why a second token could enter a block while it runs ("" when none can): under ce the abstract net holds
/// an entering transition back only because the macro place is marked, which the expanded net does not do
/// unless the block keeps an entry place marked; under pt the macro place would hold two tokens.
std::string reentry_problem(const AnalysisReport& abstract, const std::vector<RefinementCheck>& blocks,
                            const std::vector<std::string>& macros) {
  for (const auto& macro : macros) {
    const RefinementCheck* block = block_of(blocks, macro);
    if (abstract.semantics == net::Semantics::PT) {
      const auto it = abstract.max_tokens_per_place.find(macro);
      if (it != abstract.max_tokens_per_place.end() && it->second > 1) {
        return "macro place '" + macro + "' can hold " + std::to_string(it->second) +
               " tokens in the abstract net: a block is checked with one";
      }
      continue;
    }
    if (block->holds_entry) continue;
    for (const auto& c : abstract.contact) {
      if (std::find(c.full_places.begin(), c.full_places.end(), macro) == c.full_places.end()) continue;
      std::string after;
      for (const auto& t : c.witness) after += " " + t;
      return "after [" + after + " ] only the marked macro place '" + macro + "' holds '" + c.transition +
             "' back; in the expanded net its entry is free again once the block has started, so a second "
             "token could enter it";
    }
    if (abstract.contact_count > abstract.contact.size()) {
      return "more contact situations than listed: cannot tell whether a second token could enter macro place '" +
             macro + "'";
    }
  }
  return "";
}

}  // namespace

CompositionalReport analyze_compositionally(const net::Net& net, std::vector<RefinementCheck> blocks,
                                            net::Semantics semantics, AnalysisOptions options) {
  CompositionalReport report;
  report.blocks = std::move(blocks);
  net::Net abstract = net;
  std::vector<std::string> macros;
  for (auto& p : abstract.places) {
    if (p.subnet.empty()) continue;
    macros.push_back(p.id);
    p.subnet.clear();
  }
  for (const auto& macro : macros) {
    const RefinementCheck* block = block_of(report.blocks, macro);
    if (block == nullptr || !block->proper.value_or(false)) {
      report.refused = block == nullptr ? "macro place '" + macro + "' was not checked" : describe(*block);
      return report;
    }
    if (auto problem = boundary_problem(net, macro); !problem.empty()) {
      report.refused = std::move(problem);
      return report;
    }
  }
  // Properties may name places inside the blocks; the compositional answer is safe, deadlock and live only.
  abstract.properties.clear();
  const auto compiled = net::compile(abstract, semantics);
  std::map<std::string, bool> gates;
  // The blocks' own signals (done:M/x) are no signals of the abstract net.
  for (const auto& [name, value] : options.fixed_gates) {
    if (compiled->find_signal(name) >= 0) gates[name] = value;
  }
  options.fixed_gates = std::move(gates);
  options.questions = question::DEADLOCK | question::SAFE | question::LIVE |
                      (semantics == net::Semantics::CE ? question::CONTACT : 0U);
  options.properties.clear();
  options.bounds.clear();
  options.invariants = false;
  const AnalysisReport abstract_report = analyze(*compiled, options);
  report.abstract_states = abstract_report.states;
  report.abstract_edges = abstract_report.edges;
  report.partial = abstract_report.partial;
  if (auto problem = reentry_problem(abstract_report, report.blocks, macros); !problem.empty()) {
    report.refused = std::move(problem);
    return report;
  }
  report.safe = abstract_report.safe;
  report.deadlock = abstract_report.deadlock;
  report.live = abstract_report.live;
  report.deadlocks = abstract_report.deadlocks;
  return report;
}

std::string to_json(const CompositionalReport& report) {
  using Json = nlohmann::ordered_json;
  auto optional_json = [](const std::optional<bool>& b) { return b ? Json(*b) : Json(nullptr); };
  Json j;
  j["refused"] = report.refused.empty() ? Json(nullptr) : Json(report.refused);
  j["abstract"] = {{"states", report.abstract_states}, {"edges", report.abstract_edges}, {"partial", report.partial}};
  j["blocks"] = Json::object();
  for (const auto& b : report.blocks) j["blocks"][b.macro] = b.states;
  j["safe"] = optional_json(report.safe);
  j["deadlock"] = optional_json(report.deadlock);
  j["live"] = optional_json(report.live);
  j["deadlocks"] = Json::array();
  for (const auto& d : report.deadlocks) j["deadlocks"].push_back({{"marking", d.marking}, {"witness", d.witness}});
  return j.dump();
}

std::string to_text(const CompositionalReport& report) {
  std::ostringstream out;
  auto verdict = [](const std::optional<bool>& b) { return b ? (*b ? "yes" : "no") : "unknown (partial)"; };
  out << "compositional:";
  // A refusal before the abstract net's search leaves no state of it to tell.
  const char* separator = " ";
  if (report.abstract_states > 0) {
    out << " abstract net " << report.abstract_states << " states, " << report.abstract_edges << " edges";
    separator = "; ";
  }
  for (const auto& b : report.blocks) {
    out << separator << b.macro << " " << b.states << " states";
    separator = "; ";
  }
  out << "\n";
  if (!report.refused.empty()) {
    out << "  no conclusion for the expanded net: " << report.refused << "\n";
    return out.str();
  }
  out << "  expanded net (concluded): safe: " << verdict(report.safe) << ", deadlock: " << verdict(report.deadlock)
      << ", live: " << verdict(report.live) << "\n";
  for (const auto& d : report.deadlocks) {
    out << "    dead marking {";
    for (const auto& [place, k] : d.marking) out << " " << place;
    out << " } of the abstract net after [";
    for (const auto& t : d.witness) out << " " << t;
    out << " ]\n";
  }
  return out.str();
}

}  // namespace cellnet::analysis
