// SPDX-License-Identifier: Apache-2.0
// The contest's formulas as properties and bounds of one search: `EF φ` holds when φ is reachable, `AG φ` when
// ¬φ is not; an upper bound is the greatest token sum over the reachable markings.
#include "cellnet/analysis/contest_formulas.hpp"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

namespace cellnet::analysis {
namespace {

using Kind = net::ContestFormula::Kind;

std::set<std::string> ids_of(const std::vector<net::ContestFormula>& formulas) {
  std::set<std::string> ids;
  for (const auto& f : formulas) ids.insert(f.id);
  return ids;
}

/// What decided the answers of this report, in the contest's words.
std::vector<std::string> techniques_of(const AnalysisReport& report) {
  std::vector<std::string> techniques = {"EXPLICIT"};
  for (const auto& r : report.reductions) {
    if (r == "stubborn-sets") techniques.push_back("STUBBORN_SETS");
    if (r == "structural") techniques.push_back("STRUCTURAL_REDUCTION");
  }
  return techniques;
}

}  // namespace

void ask_formulas(const std::vector<net::ContestFormula>& formulas, AnalysisOptions& options) {
  if (formulas.empty()) return;
  for (const auto& f : formulas) {
    if (f.kind == Kind::PLACE_BOUND) {
      options.bounds.push_back(Bound{f.id, f.bound});
    } else {
      const auto kind = f.kind == Kind::EXISTS_FINALLY ? net::PropertyKind::REACHABLE : net::PropertyKind::ALWAYS;
      options.properties.push_back(net::Property{f.id, kind, f.condition, f.where});
    }
  }
  options.questions |= question::PROPERTIES;
}

std::vector<FormulaAnswer> formula_answers(const std::vector<net::ContestFormula>& formulas,
                                           const AnalysisReport& report) {
  std::vector<FormulaAnswer> out;
  for (const auto& f : formulas) {
    FormulaAnswer a;
    a.id = f.id;
    a.techniques = techniques_of(report);
    if (f.kind == Kind::PLACE_BOUND) {
      const auto it = std::find_if(report.bounds.begin(), report.bounds.end(),
                                   [&](const BoundResult& b) { return b.name == f.id; });
      if (it != report.bounds.end() && it->value) a.answer = std::to_string(*it->value);
    } else {
      const auto it = std::find_if(report.properties.begin(), report.properties.end(),
                                   [&](const PropertyResult& p) { return p.name == f.id; });
      if (it != report.properties.end() && it->holds) a.answer = *it->holds ? "TRUE" : "FALSE";
    }
    out.push_back(std::move(a));
  }
  return out;
}

void drop_formulas(const std::vector<net::ContestFormula>& formulas, AnalysisReport& report) {
  const std::set<std::string> ids = ids_of(formulas);
  std::erase_if(report.properties, [&](const PropertyResult& p) { return ids.count(p.name) != 0; });
  std::erase_if(report.bounds, [&](const BoundResult& b) { return ids.count(b.name) != 0; });
}

std::string formulas_text(const std::vector<FormulaAnswer>& answers) {
  std::string out;
  for (const auto& a : answers) {
    out += "FORMULA " + a.id + " " + a.answer.value_or("CANNOT_COMPUTE");
    if (a.answer) {
      out += " TECHNIQUES";
      for (const auto& t : a.techniques) out += " " + t;
    }
    out += "\n";
  }
  return out;
}

std::string formulas_json(const std::vector<FormulaAnswer>& answers) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& a : answers) {
    nlohmann::ordered_json j;
    j["id"] = a.id;
    j["answer"] = a.answer ? nlohmann::ordered_json(*a.answer) : nlohmann::ordered_json(nullptr);
    j["techniques"] = a.techniques;
    list.push_back(std::move(j));
  }
  return list.dump();
}

}  // namespace cellnet::analysis
