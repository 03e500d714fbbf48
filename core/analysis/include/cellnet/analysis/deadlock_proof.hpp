// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A structural proof that a place/transition net has no reachable dead marking (issue 18 items 4 and
/// 8), tried before any state is searched: the conditions every reachable dead marking meets have no solution.

#include <cstdint>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis {

/// Whether the proof's conditions hold for every dead marking of the net: pt semantics, no gates, and every
/// input and read arc of weight 1 (then a transition that cannot fire has an empty input or read place).
bool deadlock_proof_applies(const net::CompiledNet& net);

/// True when no reachable marking of `net` can be dead, shown by a bounded search for a set E of empty places
/// that every dead marking's empty places form and that no reachable marking's can: (1) every transition has an
/// input or read place in E; (2) every conserved set of places (each transition's token changes on it sum to
/// zero, so its token count never changes) that starts with a token keeps a place outside E; tried first
/// alone, then with (3) the support of every semi-positive p-invariant that starts with a token keeps a place
/// outside E (Farkas, bounded as for the implicit places). No such E: no dead marking. False when E exists
/// (the net may or may not deadlock) or after `max_decisions` decisions of a search.
/// @pre deadlock_proof_applies(net). @note Pure.
bool proves_deadlock_free(const net::CompiledNet& net, std::uint64_t max_decisions = 100'000);

}  // namespace cellnet::analysis
