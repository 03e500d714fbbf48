// SPDX-License-Identifier: Apache-2.0
#pragma once
// A net whose split by controller is not equivalent, shared by the decomposition tests of core and of the CLI.

namespace cellnet::test {

/// Shared transition t of controllers A and B. The leader A commits while B's output `x` is empty, but B's
/// own `fill` may mark x before B takes its part: the handshake gets stuck, which t alone never does.
inline constexpr const char* RACY_SHARED_TRANSITION = R"(net: racy
places:
  - {id: a, tokens: 1, controller: A}
  - {id: a_done, controller: A}
  - {id: b, tokens: 1, controller: B}
  - {id: y, tokens: 1, controller: B}
  - {id: x, controller: B}
transitions:
  - {id: t, in: [a, b], out: [a_done, x]}
  - {id: fill, in: [y], out: [x]}
)";

}  // namespace cellnet::test
