// SPDX-License-Identifier: Apache-2.0
#pragma once
// A split cell resumed with some controllers fresh (`--resume-or-fresh`, their journals empty): whether that fits
// what the resumed ones journaled.

#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/split_plan.hpp"

namespace cellnet::runtime::detail {

/// Why the controllers `fresh` of `plan` cannot start from their initial marking while the others resume from
/// their journals: for each gate a fresh one owns (a `place:`, `done:`, `failed:` or `timeout:` gate, not a
/// device's signal, which its device sets at any start) whose mirror a record of a resumed part's journal
/// changed, a FILE: error line saying the fresh one ran and lost its journal (a mirror changes only when its
/// owner sent another value than the one it started with). Empty when none: then the fresh ones sent nothing
/// but their initial values, which the others' mirrors hold, and what the others sent them arrives again, since
/// every resumed part sends each gate it owns afresh.
std::vector<std::string> fresh_part_conflicts(const CellConfig& config, const SplitPlan& plan,
                                              const std::vector<std::string>& fresh);

}  // namespace cellnet::runtime::detail
