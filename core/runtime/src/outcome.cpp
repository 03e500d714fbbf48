// SPDX-License-Identifier: Apache-2.0
// Combining outcomes.
#include "cellnet/runtime/outcome.hpp"

namespace cellnet::runtime {

Outcome worse(Outcome a, Outcome b) {
  const auto rank = [](Outcome o) {
    switch (o) {
      case Outcome::OK:
        return 0;
      case Outcome::REFUSED:
        return 1;
      case Outcome::USAGE:
      case Outcome::FAULT:
      case Outcome::NO_CELL:
        return 2;
    }
    return 2;
  };
  if (rank(a) == 2 || rank(b) == 2) return Outcome::FAULT;
  return rank(a) >= rank(b) ? a : b;
}

}  // namespace cellnet::runtime
