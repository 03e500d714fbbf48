// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Hot reload of a running cell's net (issue 7): the net's identity, what a swap may not drop, and the
/// analysis that refuses a net with a reachable deadlock or contact situation.

#include <cstdint>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/condition.hpp"
#include "cellnet/net/identity.hpp"
#include "cellnet/engine/engine.hpp"

namespace cellnet::runtime {

/// Which net a cell runs: its name, file, content hash, and how many reloads brought it there.
struct NetIdentity {
  std::string name;
  std::string file;
  std::uint64_t hash = 0;        ///< net::content_hash() of the flat net
  std::uint64_t generation = 0;  ///< 0 for the net the cell started with, +1 per reload
};

/// Why `next` cannot take over from `running` without dropping something: a marked place it lacks or cannot
/// hold, a running command whose place it does not bind to the same device, a forced signal it lacks. Each
/// entry names the place or signal and why. Empty when the swap keeps everything.
std::vector<std::string> reload_refusals(const engine::Engine& running, const net::CompiledNet& next);

/// The verdict of the analysis a reload runs before the swap.
struct ReloadAnalysis {
  std::vector<std::string> refusals;  ///< a reachable deadlock, contact situation or broken property, with its witness
  std::uint64_t states = 0;
  bool partial = false;  ///< max_states stopped the search: what was not explored is not vouched for
};

/// Explores `next` from its initial marking with every gate free, at most `max_states` states, for a deadlock, a
/// contact situation and a marking that breaks one of `properties` (the new net file's, bound to `next`).
/// @note Any thread; the supervisor runs it off the engine thread, so a large net never stalls the firing.
ReloadAnalysis analyse_for_reload(const net::CompiledNet& next, std::uint64_t max_states,
                                  std::vector<net::Property> properties = {});

}  // namespace cellnet::runtime
