// SPDX-License-Identifier: Apache-2.0
#pragma once
// The choices an `external` conflict waits for (paper Fig. 6, 7): which conflicts are pending, and taking one.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"

namespace cellnet::runtime::detail {

/// One conflict waiting for the upper level: its decision place and the transitions it may choose.
struct PendingChoice {
  std::string conflict;                 ///< the input place the candidates share (the decision place)
  std::vector<std::string> candidates;  ///< transition ids, in net order
};

/// The conflicts `engine` waits on under `external` arbitration, one per decision place.
std::vector<PendingChoice> pending_choices(const engine::Engine& engine);

/// `[{"conflict", "candidates"}]`, as `cellnet status --json` shows them under `choices`.
nlohmann::json choices_json(const std::vector<PendingChoice>& choices);

/// Checks that `transition` is a candidate of a pending conflict and lets it win (Engine::choose); returns
/// the conflict it settles. Throws ipc::ControlError `no_such_transition` (with a did-you-mean over the net's
/// transitions) or `not_pending` (with the candidates there are) otherwise.
/// @note The engine thread, between two cycles.
PendingChoice choose(engine::Engine& engine, const std::string& transition);

}  // namespace cellnet::runtime::detail
