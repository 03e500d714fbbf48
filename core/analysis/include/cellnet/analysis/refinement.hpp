// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Whether each macro place's subnet is a proper refinement (paper section 4.1: "places of the net are
/// substituted by a subnet in a manner which maintains ... liveness and safeness"), checked on the subnet alone.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::analysis {

/// One macro place's subnet checked as a block. It starts with one token in each entry place (and its own
/// tokens, such as mutexes, where the file puts them); it is proper when every run stays safe (no place above its
/// capacity, under ce no transition held back by a marked output), from every reachable marking its exit
/// marking (its own tokens back home and one in each exit place) can be reached, whenever the exit places
/// are all marked the block is in exactly that marking and nothing of it can fire there (so taking the exit
/// leaves the block empty), and every transition of the block fires on some run. Gates are free, as in analyze.
struct RefinementCheck {
  std::string macro;           ///< the macro place, named as after expansion (`to_station`, `outer/inner`)
  std::string subnet;          ///< the subnet file, as the net file resolves it
  base::SourceLocation where;  ///< of the macro place
  std::optional<bool> proper;  ///< null when the block's search stopped before it was decided
  std::string reason;          ///< why it is not proper (or why undecided), for a person; "" when proper
  std::vector<std::string> witness;  ///< the block's firing sequence from its entry to where it fails
  std::uint64_t states = 0;          ///< reachable markings of the block
  /// Some entry place stays marked from the entry to the exit (Fig. 4(b)'s dummy place): the block itself
  /// refuses a second token while it runs.
  bool holds_entry = false;
};

/// What bounds a block's search.
struct RefinementOptions {
  std::uint64_t max_states = 1'000'000;     ///< per block; beyond it the check is undecided
  std::map<std::string, bool> fixed_gates;  ///< `--gates`, named as in the expanded net
  std::optional<net::Semantics> semantics;  ///< the firing rule (default: the net's own)
};

/// Checks every macro place of `net` (as read, before expansion: read_net_file), and those of its subnets,
/// in the order they are written. Subnets are loaded from their files (their own macros expanded).
std::vector<RefinementCheck> check_refinements(const net::Net& net, const RefinementOptions& options);

/// True when every check says proper.
bool all_proper(const std::vector<RefinementCheck>& checks);

/// `{MACRO: {subnet, line, proper, states, holds_entry, reason, witness}}` as one JSON object.
std::string to_json(const std::vector<RefinementCheck>& checks);

/// One line per macro, for a person.
std::string to_text(const std::vector<RefinementCheck>& checks);

/// The message of a check that is not proper: "macro place 'M' (subnet S) is no proper refinement: ...".
std::string describe(const RefinementCheck& check);

}  // namespace cellnet::analysis
