// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two-robot deadlock of paper Fig. 9, shared by the analysis tests of core and of the command line.

namespace cellnet::test {

/// Two robots take two shared resources in opposite order; each ends holding one and waiting for the
/// other (one dead marking, reached by r1_takeA and r2_takeB). A is declared a mutex place.
inline constexpr const char* TWO_ROBOT_DEADLOCK = R"(net: fig9
places:
  - {id: r1_idle, tokens: 1}
  - {id: r2_idle, tokens: 1}
  - {id: A, tokens: 1, mutex: true}
  - {id: B, tokens: 1}
  - r1_hasA
  - r1_hasAB
  - r2_hasB
  - r2_hasBA
transitions:
  - {id: r1_takeA, in: [r1_idle, A], out: [r1_hasA]}
  - {id: r1_takeB, in: [r1_hasA, B], out: [r1_hasAB]}
  - {id: r1_release, in: [r1_hasAB], out: [r1_idle, A, B]}
  - {id: r2_takeB, in: [r2_idle, B], out: [r2_hasB]}
  - {id: r2_takeA, in: [r2_hasB, A], out: [r2_hasBA]}
  - {id: r2_release, in: [r2_hasBA], out: [r2_idle, A, B]}
)";

}  // namespace cellnet::test
