// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Implicit (redundant) places found from invariants (issue 18 item 4): a place whose tokens are, in every
/// reachable marking, a non-negative combination of other places' tokens plus a constant, and whose tokens
/// never hold back a firing. Removing such places keeps every firing sequence, so the reachability graph is the
/// same (each marking loses only the removed places' counts, which the combinations give back).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis {

/// A place found implicit: divisor x m(place) = sum of coefficient x m(term) + constant in every reachable
/// marking, every term a place that is kept and every coefficient positive.
struct ImplicitPlace {
  std::string place;
  std::vector<std::pair<std::string, std::int64_t>> terms;
  std::int64_t constant = 0;
  std::int64_t divisor = 1;

  /// The place's tokens in a marking given by `tokens_of(place id)` over the kept places.
  template <typename TokensOf>
  [[nodiscard]] std::uint32_t tokens(TokensOf tokens_of) const {
    std::int64_t sum = constant;
    for (const auto& [q, c] : terms) sum += c * static_cast<std::int64_t>(tokens_of(q));
    return sum <= 0 ? 0 : static_cast<std::uint32_t>(sum / divisor);
  }
};

/// The implicit places of a pt net that may go (`removable[p]`; a place a property reads must stay), each
/// proved by one of two kinds of combination, then checked to hold back no firing (for every transition t that
/// consumes or reads p: the combination's least value when t's other input and read places hold their weights
/// covers p's weight, so p is marked enough whenever the rest of t is):
///  - the difference of two semi-positive p-invariants y1 - k y2 (y1 has p, y2 does not and k y2 >= y1
///    elsewhere; y2 one minimal invariant, or a sum of them that covers y1's other places):
///    y1(p) m(p) = sum (k y2 - y1)(q) m(q) + y1.m0 - k y2.m0;
///  - a place q with the same incidence row as p: m(p) = m(q) + m0(p) - m0(q).
/// Each check is made on the original net, so every place found can go together with the others: none of them
/// ever holds back a firing there. Bounded work: the first kind only for nets of at most 2 million places x
/// transitions (the invariants' matrix is dense), with at most `max_invariants` invariants and 200,000 pairs
/// of them tried. @note Pure.
std::vector<ImplicitPlace> find_implicit_places(const net::CompiledNet& net, const std::vector<bool>& removable,
                                                std::size_t max_invariants = 400);

}  // namespace cellnet::analysis
