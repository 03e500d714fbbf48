// SPDX-License-Identifier: Apache-2.0
#pragma once
// A net whose state space doubles with each switch and whose first dead marking is one firing away, shared by the
// analysis tests of core and of the command line (an analysis that stops once it is answered stops at once).

#include <string>

namespace cellnet::test {

/// `n` switches that toggle while `alive` is marked, and `die`, which stops them all: 2^n live states and as many
/// dead ones, the first dead marking one firing away. With `split` every place has a controller (`dead` is b's,
/// the others a's), so `die` becomes a shared transition when the net is split by controller.
inline std::string switches(int n, bool split = false) {
  const std::string a = split ? ", controller: a" : "";
  std::string places = "places:\n  - {id: alive, tokens: 1" + a + "}\n  - " +
                       (split ? std::string("{id: dead, controller: b}") : std::string("dead")) + "\n";
  std::string transitions = "transitions:\n  - {id: die, in: [alive], out: [dead]}\n";
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i);
    places += "  - {id: off" + k + ", tokens: 1" + a + "}\n  - " + (split ? "{id: on" + k + a + "}" : "on" + k) + "\n";
    transitions += "  - {id: up" + k + ", in: [off" + k + "], out: [on" + k + "], read: [alive]}\n";
    transitions += "  - {id: down" + k + ", in: [on" + k + "], out: [off" + k + "], read: [alive]}\n";
  }
  return "net: switches\n" + places + transitions;
}

}  // namespace cellnet::test
