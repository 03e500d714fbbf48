// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Reading the Model Checking Contest's formula files (ReachabilityCardinality, ReachabilityFireability,
/// UpperBounds: the contest's XML property language, http://mcc.lip6.fr/) into the conditions of
/// net/condition.hpp, so that `cellnet analyze --formulas` decides them like the net file's properties.

#include <string>
#include <string_view>
#include <vector>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/condition.hpp"

namespace cellnet::net {

/// One formula of a contest file: `EF φ` or `AG φ` over the markings, or the most tokens a set of places holds.
struct ContestFormula {
  enum class Kind { EXISTS_FINALLY, ALL_GLOBALLY, PLACE_BOUND };
  std::string id;  ///< as the file gives it (`Dekker-PT-010-ReachabilityCardinality-2025-07`)
  Kind kind = Kind::EXISTS_FINALLY;
  Condition condition;  ///< φ (EXISTS_FINALLY, ALL_GLOBALLY)
  TokenSum bound;       ///< the places summed (PLACE_BOUND)
  base::SourceLocation where;  ///< of the `<property>` element
};

/// The formulas of a file, or what is wrong with it (FILE:LINE:COL).
struct ContestFormulasResult {
  std::vector<ContestFormula> formulas;
  base::Diagnostics diagnostics;
  [[nodiscard]] bool ok() const { return diagnostics.ok(); }
};

/// Parses a contest `<property-set>` document; `file` names it in messages. Never throws. A formula outside the
/// reachability and upper-bound fragment (CTL or LTL operators nested inside φ) is refused with its place.
ContestFormulasResult parse_contest_formulas(std::string_view text, const std::string& file);

/// Reads and parses one contest formula file.
ContestFormulasResult read_contest_formulas_file(const std::string& path);

/// Resolves the place and transition names of `formulas` to `net`'s numbers (with did-you-mean); false when one
/// is unknown.
bool bind_contest_formulas(std::vector<ContestFormula>& formulas, const CompiledNet& net,
                           base::Diagnostics& diagnostics);

}  // namespace cellnet::net
