// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Splitting one net into one net per controller (paper section 3, Fig. 11): every shared transition
/// becomes a handshake of internal gate signals (`place:` gates) between the controllers it touches.

#include <optional>
#include <string>
#include <vector>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::analysis {

/// One `place:` (or status) gate read by a controller that does not own the place: a message to carry.
struct GateLink {
  std::string gate;  ///< as written, e.g. `place:handover/ready_mobile`
  std::string place;
  std::string from;  ///< the controller owning the place
  std::string to;    ///< the controller whose transition reads the gate
};

/// How one shared transition was carried out: its leader and the places and transitions added for it.
struct SharedSplit {
  std::string transition;  ///< the original id; the leader's commit keeps it
  std::string leader;
  std::vector<std::string> followers;
  std::vector<std::string> added_places;
  std::vector<std::string> added_transitions;
};

/// The parts of a decomposed net and the gate mapping the runtime needs to connect them.
struct Decomposition {
  std::vector<std::string> controllers;  ///< in the order they first appear in the net
  /// One net per controller, same order. A part also lists, as places without arcs whose `controller` is
  /// another one, the foreign places its gates read (mirrors), so each part loads and checks on its own.
  std::vector<net::Net> parts;
  std::vector<GateLink> gates;
  std::vector<SharedSplit> shared;
  std::vector<std::string> auxiliary;  ///< every place the construction added (empty when no handshake runs)
};

/// A decomposition when the net could be split, and why not otherwise.
struct DecomposeResult {
  std::optional<Decomposition> decomposition;
  base::Diagnostics diagnostics;
  /// True when the net was split.
  [[nodiscard]] bool ok() const { return decomposition.has_value() && diagnostics.ok(); }
};

/// Splits a flat, valid net (load_net) by the `controller` tag of its places. A transition whose arcs stay in
/// one controller goes to it; one whose arcs reach several (a shared transition) is replaced by the
/// construction of section 3: its leader (its own controller, else the one of its first input) commits it
/// once every follower has offered its inputs (a `ready` place in parallel to the inputs, made by a
/// source-like `offer` transition and read by the leader through `place:` gates); each follower then takes
/// its outputs and acknowledges. Refused (as diagnostics) when a place has no controller, a placeless
/// transition names none, or a follower's output place of a shared ce transition has a capacity above 1.
DecomposeResult decompose(const net::Net& net);

/// True when the place of a part is a mirror: it belongs to another controller and only gates read it.
bool is_mirror(const net::Place& place, const std::string& controller);

}  // namespace cellnet::analysis
