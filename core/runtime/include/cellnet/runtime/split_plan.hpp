// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A cell run split by controller (paper Fig. 10, 11): which part of the decomposed net each
/// controller's supervisor runs, which devices it hosts, and which gates travel between them.

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/analysis/decomposition.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::runtime {

/// One gate a controller reads that another owns: a `place:` or status gate of a mirror place, or a signal of a
/// device another controller hosts. Its index in SplitPlan::links numbers it on the wire.
struct SplitLink {
  std::string gate;  ///< as the nets write it: `place:P`, `done:P`, `vision.parts_present`
  std::size_t from = 0;  ///< owner: index into SplitPlan::parts
  std::size_t to = 0;    ///< reader
};

/// What one controller's supervisor runs.
struct SplitPart {
  std::string controller;
  net::Net net;                           ///< its part of the decomposed net (mirrors included)
  std::vector<std::string> devices;  ///< the cell's devices it hosts, in the configuration's order
};

/// A cell split by controller. Every supervisor of the split computes the same plan from the same files.
struct SplitPlan {
  std::vector<SplitPart> parts;  ///< in the order the controllers first appear in the net
  std::vector<SplitLink> links;
  /// The index of the part of `controller`, or -1.
  [[nodiscard]] int find(const std::string& controller) const;
};

/// A plan when the cell can run split, and every reason it cannot otherwise (as FILE:LINE:COL messages).
struct SplitPlanResult {
  std::optional<SplitPlan> plan;
  std::vector<std::string> errors;
};

/// Splits `net` (the cell's, loaded) by the `controller` tags of its places (decompose()) and gives each device
/// to the controller whose action places command it; a device no action names goes to the first controller that
/// reads its signals (else the first). Refused when the net cannot be split, a device serves two controllers,
/// or there are more controllers than a gate board holds.
SplitPlanResult plan_split(const CellConfig& config, const net::Net& net);

/// A cell's net and its split.
struct LoadedSplit {
  net::Net net;
  SplitPlan plan;
};

/// Loads the cell's net and splits it (plan_split); nullopt, with every reason written to `err`, when it cannot.
std::optional<LoadedSplit> load_split(const CellConfig& config, std::ostream& err);

/// For a resume (`resume` true; else load_split): loads the net the parts' journals were written for, which a
/// split reload started anew with the new net's file, and sets `config.net` to it (a line on `log` says so);
/// else the configuration's net. `part` (not empty: `--part`) looks at that part's journal alone, since its
/// others may run elsewhere. nullopt, with the reason on `err`, when the split's journals name different nets.
std::optional<LoadedSplit> load_split_to_resume(CellConfig& config, const std::string& part, bool resume,
                                                std::ostream& log, std::ostream& err);

/// The controllers of `plan` whose journals (part_journal_path) hold no records, in the plan's order: with
/// `--resume-or-fresh` they start fresh while the others resume.
std::vector<std::string> parts_without_records(const CellConfig& config, const SplitPlan& plan);

/// The name of one part's cell, `CELL.CONTROLLER` (its segment is ipc::segment_name(CELL, CONTROLLER)).
std::string part_cell_name(const std::string& cell, const std::string& controller);

/// The journal of one part of a split cell whose configuration names `journal`: the controller's name before
/// the extension (`cell.journal` -> `cell.arm.journal`, `log` -> `log.arm`); empty when `journal` is.
std::string part_journal_path(const std::string& journal, const std::string& controller);

}  // namespace cellnet::runtime
