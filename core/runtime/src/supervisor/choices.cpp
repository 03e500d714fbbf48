// SPDX-License-Identifier: Apache-2.0
// Pending external choices grouped by their decision place, and the upper level's choice of one.
#include "supervisor/choices.hpp"

#include <algorithm>

#include "cellnet/base/suggest.hpp"
#include "cellnet/ipc/control_socket.hpp"

namespace cellnet::runtime::detail {
namespace {

/// The first input place `t` shares with `u`, or -1.
std::int64_t shared_input(const net::CompiledNet& net, net::TransitionId t, net::TransitionId u) {
  for (const auto& a : net.inputs[t]) {
    for (const auto& b : net.inputs[u]) {
      if (a.place == b.place) return a.place;
    }
  }
  return -1;
}

}  // namespace

std::vector<PendingChoice> pending_choices(const engine::Engine& engine) {
  const net::CompiledNet& net = engine.net();
  const std::vector<net::TransitionId> waiting = engine.pending_choices();
  std::vector<PendingChoice> out;
  std::vector<std::vector<net::TransitionId>> members;  // per entry of out
  for (const net::TransitionId t : waiting) {
    bool placed = false;
    for (std::size_t g = 0; g < out.size() && !placed; ++g) {
      for (const net::TransitionId u : members[g]) {
        if (shared_input(net, t, u) < 0) continue;
        out[g].candidates.push_back(net.transition_ids[t]);
        members[g].push_back(t);
        placed = true;
        break;
      }
    }
    if (placed) continue;
    // A new conflict, named by the first input place t shares with another waiting transition.
    std::string conflict;
    for (const net::TransitionId u : waiting) {
      if (const auto p = u == t ? -1 : shared_input(net, t, u); p >= 0) {
        conflict = net.place_ids[static_cast<std::size_t>(p)];
        break;
      }
    }
    if (conflict.empty() && !net.inputs[t].empty()) conflict = net.place_ids[net.inputs[t].front().place];
    out.push_back({conflict, {net.transition_ids[t]}});
    members.push_back({t});
  }
  return out;
}

nlohmann::json choices_json(const std::vector<PendingChoice>& choices) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : choices) out.push_back({{"conflict", c.conflict}, {"candidates", c.candidates}});
  return out;
}

PendingChoice choose(engine::Engine& engine, const std::string& transition) {
  const net::CompiledNet& net = engine.net();
  const auto t = net.find_transition(transition);
  if (t < 0) {
    throw ipc::ControlError("no_such_transition", "net '" + net.name + "' has no transition '" + transition + "'" +
                                                      base::did_you_mean(transition, net.transition_ids));
  }
  const auto choices = pending_choices(engine);
  for (const auto& c : choices) {
    if (std::find(c.candidates.begin(), c.candidates.end(), transition) == c.candidates.end()) continue;
    engine.choose(static_cast<net::TransitionId>(t));
    return c;
  }
  std::vector<std::string> candidates;
  std::string pending;
  for (const auto& c : choices) {
    candidates.insert(candidates.end(), c.candidates.begin(), c.candidates.end());
    std::string list;
    for (const auto& name : c.candidates) list += (list.empty() ? "" : ", ") + name;
    pending += (pending.empty() ? "" : "; ") + c.conflict + ": " + list;
  }
  throw ipc::ControlError("not_pending",
                          "transition '" + transition + "' is not a candidate of a pending choice (" +
                              (pending.empty() ? std::string("no choice is pending") : "pending: " + pending) + ")" +
                              base::did_you_mean(transition, candidates));
}

}  // namespace cellnet::runtime::detail
