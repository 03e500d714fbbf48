// SPDX-License-Identifier: Apache-2.0
#pragma once
// The explorer's static preparation: which transitions fixed gates rule out, which transitions a state tests
// (those watched by its marked places) and which of them make the same successor, and whether markings fit a
// bit set.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::analysis::state_space {

/// Which transitions a state tests, and which of them make the same successor. Transitions with the same inputs
/// and outputs (a guard unfolded into one transition per value it reads, like Dekker's `withdraw_i_j` for every
/// j) reach the same marking from any marking: a group of them makes one successor, looked up once, with an arc
/// for each of its enabled members.
struct Watch {
  std::vector<std::uint32_t> begin;         // per place, into list
  std::vector<std::uint32_t> list;          // groups watched by the place
  std::vector<std::uint32_t> always;        // groups with no input, read or place gate to watch
  std::vector<std::uint32_t> member_begin;  // per group, into members (plus one end)
  std::vector<net::TransitionId> members;   // a group's transitions in id order (see each_enabled for theirs)
};

/// Per transition, true when the fixed gates contradict it (or it needs a signal true and false at once).
std::vector<bool> blocked_by_gates(const net::CompiledNet& net, const std::map<std::string, bool>& fixed);

/// Groups the transitions not `blocked` by effect and watches each group on one place all its members need.
Watch make_watch(const net::CompiledNet& net, const std::vector<bool>& blocked);

/// True when every reachable marking can be a bit set as far as the static data goes.
bool bit_store_possible(const net::CompiledNet& net);

}  // namespace cellnet::analysis::state_space
