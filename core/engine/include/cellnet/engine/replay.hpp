// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Replay: a recorded run's inputs (signals, end statuses, acknowledgements, choices, samples) fed to an engine
/// again, for `cellnet replay`.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"

namespace cellnet::engine {

/// One input the cell received, in the order it received it.
struct ReplayInput {
  enum class Kind { SIGNAL, STATUS, ACK, RELOAD, CHOICE, SAMPLE };
  Kind kind = Kind::SIGNAL;
  /// signal (SIGNAL, ACK), action place (STATUS), the reloaded net's file (RELOAD) or the transition the upper
  /// level chose in an external conflict (CHOICE), or the sample `DEVICE.SAMPLE` (SAMPLE)
  std::string name;
  bool value = false;                         ///< SIGNAL
  CommandStatus status = CommandStatus::DONE;  ///< STATUS
  double time = 0;         ///< cell clock, seconds
  std::uint64_t batch = 0;  ///< inputs with the same batch reached the engine with no firing between them
  std::vector<double> values;  ///< SAMPLE: the sample's values (what derived signals compare)
};

/// What the engine did with the inputs.
struct ReplayResult {
  std::vector<std::string> firings;   ///< the transitions fired, in firing order (named by the net that ran then)
  std::vector<double> firing_times;   ///< cell clock of each firing
  std::vector<std::string> notes;     ///< inputs the net has no use for (unknown names, no running command)
  bool limit_reached = false;         ///< stopped at max_firings
};

/// Loads the net of a RELOAD input: the compiled net, or null with `error` set.
using ReplayNetLoader = std::function<std::shared_ptr<const net::CompiledNet>(const std::string& file, std::string& error)>;

/// Runs `net` from its initial marking: fires what is enabled, then for each batch moves the clock to the
/// batch's time (timeouts fire there), applies its inputs and fires until quiescent. A RELOAD input swaps in
/// the net `load` gives, carrying the marking over as the cell's reload does (a net that does not load stops
/// the replay there, with a note).
ReplayResult replay_inputs(std::shared_ptr<const net::CompiledNet> net, const std::vector<ReplayInput>& inputs,
                           std::uint64_t max_firings, const ReplayNetLoader& load = {});

}  // namespace cellnet::engine
