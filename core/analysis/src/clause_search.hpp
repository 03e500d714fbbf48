// SPDX-License-Identifier: Apache-2.0
#pragma once
// A small satisfiability search over clauses (DPLL: unit propagation with two watched literals, chronological
// backtracking, no learning), bounded by a number of decisions. It decides the few-hundred-variable clause
// sets of the structural deadlock proof (deadlock_proof.hpp); it is no general-purpose SAT solver.

#include <cstdint>
#include <vector>

namespace cellnet::analysis::detail {

/// A literal: variable v true is 2v, false is 2v + 1.
using Literal = std::uint32_t;
inline Literal positive(std::uint32_t v) { return 2 * v; }
inline Literal negative(std::uint32_t v) { return 2 * v + 1; }

/// The answer of a bounded search.
enum class Satisfiable { YES, NO, UNKNOWN };

/// Whether some assignment of `variables` variables makes every clause (a disjunction of literals) true;
/// UNKNOWN once `max_decisions` decisions (each branch tried counts) were made without an answer. Variables
/// are decided in order, false first. @note Pure; time linear in the clauses per decision.
Satisfiable satisfiable(std::uint32_t variables, const std::vector<std::vector<Literal>>& clauses,
                        std::uint64_t max_decisions);

}  // namespace cellnet::analysis::detail
