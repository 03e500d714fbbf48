// SPDX-License-Identifier: Apache-2.0
#pragma once
// The segment a split cell's controllers share on one machine: the shared variables under mutex places (Fig. 18).

#include <optional>
#include <ostream>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/runtime/cell_config.hpp"

namespace cellnet::runtime::detail {

/// Makes the segment of the split cell `config` (named for the whole cell), with the shared variables of `whole`
/// (the undecomposed net), each writer known by its device's index in the cell. nullopt, with the reason
/// written to `err`, when a writer is no device of the cell or the segment cannot be made (ALREADY_RUNNING:
/// `code_out` tells a live owner apart, so a part of a cell started part by part can attach to it instead).
/// `resume`: a stale one (its maker killed) is taken over with its variables' values and holders, which the
/// controllers still running go on using.
std::optional<ipc::CellSegment> make_split_segment(const CellConfig& config, const net::CompiledNet& whole,
                                                   bool resume, std::ostream& err,
                                                   ipc::ErrorCode* code_out = nullptr);

}  // namespace cellnet::runtime::detail
