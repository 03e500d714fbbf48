// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The Model Checking Contest's formulas (issue 18 item 2) as questions of `analyze`, and their answers in
/// the contest's format: `FORMULA <id> TRUE|FALSE|<bound> TECHNIQUES <what decided it>`.

#include <optional>
#include <string>
#include <vector>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/io/mcc_formula_reader.hpp"

namespace cellnet::analysis {

/// One formula answered: `answer` is TRUE, FALSE or the bound, null when the search stopped before deciding it.
struct FormulaAnswer {
  std::string id;
  std::optional<std::string> answer;
  std::vector<std::string> techniques;  ///< the contest's words for what decided it (EXPLICIT, ...)
};

/// Adds the (bound) formulas to `options` as properties (`EF φ`: reachable φ, `AG φ`: always φ) and bounds named
/// by their ids, and asks question::PROPERTIES (nothing when there are none).
void ask_formulas(const std::vector<net::ContestFormula>& formulas, AnalysisOptions& options);

/// The answer of each formula from a report of an analysis that ask_formulas prepared.
std::vector<FormulaAnswer> formula_answers(const std::vector<net::ContestFormula>& formulas,
                                           const AnalysisReport& report);

/// Removes the formulas' entries from the report's properties and bounds (so the rest of the report shows only
/// what the net itself states).
void drop_formulas(const std::vector<net::ContestFormula>& formulas, AnalysisReport& report);

/// One `FORMULA <id> <answer> TECHNIQUES ...` line per formula (`CANNOT_COMPUTE` when undecided).
std::string formulas_text(const std::vector<FormulaAnswer>& answers);

/// The answers as a JSON array of `{id, answer, techniques}`.
std::string formulas_json(const std::vector<FormulaAnswer>& answers);

}  // namespace cellnet::analysis
