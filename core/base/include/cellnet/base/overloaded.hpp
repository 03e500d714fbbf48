// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Several lambdas as one visitor of a std::variant (the std::visit idiom).

namespace cellnet::base {

/// Calls whichever of its lambdas takes the visited alternative.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace cellnet::base
