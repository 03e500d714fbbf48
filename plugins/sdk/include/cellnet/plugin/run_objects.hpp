// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Shared-memory objects a plugin keeps for its cell's run (a simulated world, a learnt model): named so that
/// the supervisor, which knows nothing of any plugin, can remove them all when the cell starts fresh, and keep
/// them when it resumes.

#include <string>
#include <string_view>

namespace cellnet::plugin {

/// What every run object of `cell` is named after: `cellnet-run.CELL.` (a cell's name has no '.').
inline std::string run_object_prefix(std::string_view cell) {
  return "cellnet-run." + std::string(cell) + ".";
}

/// The POSIX shared-memory name (without the leading '/') of run object `what` of `cell`.
inline std::string run_object_name(std::string_view cell, std::string_view what) {
  return run_object_prefix(cell) + std::string(what);
}

}  // namespace cellnet::plugin
