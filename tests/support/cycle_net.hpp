// SPDX-License-Identifier: Apache-2.0
#pragma once
// The smallest live net: one token going round two places, for tests of what is read beside a net.

namespace cellnet::test {

/// `go` moves the token from idle to busy, `back` returns it: two markings, no deadlock, 1-safe.
inline const char* const CYCLE_NET = R"(net: cycle
places:
  - {id: idle, tokens: 1}
  - busy
transitions:
  - {id: go, in: [idle], out: [busy]}
  - {id: back, in: [busy], out: [idle]}
)";

}  // namespace cellnet::test
