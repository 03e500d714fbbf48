// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Structural analysis of a net: minimal invariants (Farkas) and token-free loops (paper Fig. 9).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis {

/// A semi-positive invariant: weights per place (p) or per transition (t).
struct Invariant {
  std::map<std::string, std::int64_t> weights;
  std::int64_t tokens = 0;  ///< p-invariants: the weighted token sum, the same in every reachable marking
};

/// Whether a p-invariant proves that a mutex place keeps its critical places mutually exclusive.
struct MutexProof {
  std::string place;
  bool proved = false;
  std::vector<std::string> excluded;  ///< the places of the invariant that can never hold a token together
  std::int64_t invariant = -1;        ///< index into p_invariants
};

/// Minimal semi-positive invariants (Farkas), with a flag saying whether the list is complete.
struct InvariantSet {
  std::vector<Invariant> invariants;
  bool complete = true;
};

/// Minimal semi-positive p-invariants (y C = 0) by the Farkas algorithm; stops at `limit`.
InvariantSet p_invariants(const net::CompiledNet& net, std::size_t limit);
/// Minimal semi-positive t-invariants (C x = 0) by the Farkas algorithm; stops at `limit`.
InvariantSet t_invariants(const net::CompiledNet& net, std::size_t limit);

/// Cycles of places that hold no token initially and can never gain one (paper Fig. 9), as strongly
/// connected groups of places inside the largest initially empty siphon.
std::vector<std::vector<std::string>> token_free_loops(const net::CompiledNet& net);

}  // namespace cellnet::analysis
