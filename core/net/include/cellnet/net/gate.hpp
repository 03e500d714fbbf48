// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The grammar of gate signal names.

#include <optional>
#include <string>
#include <string_view>

namespace cellnet::net {

/// What a gate listens to.
enum class GateKind {
  SIGNAL,   ///< an external signal: `start`, `vision.parts_present`, `alarm.radio`
  PLACE,    ///< `place:P`: P is marked (internal gate signal between controllers, paper Fig. 10, 11)
  DONE,     ///< `done:P`: the command sent by action place P ended well
  FAILED,   ///< `failed:P`: the command sent by action place P failed
  TIMEOUT,  ///< `timeout:P`: the command of P did not end within its timeout (an alarm)
};

/// A gate name split into its kind and the signal or place it names.
struct ParsedGate {
  GateKind kind = GateKind::SIGNAL;
  std::string name;
};

/// Parses a gate; nullopt when the text is not a signal name. A signal name is one or more identifiers
/// joined by '.', '/' or '-'; each identifier starts with a letter or '_' and holds letters, digits and '_'.
std::optional<ParsedGate> parse_gate(std::string_view text);

/// True when the text is a signal name as defined for parse_gate (no `kind:` prefix).
bool is_signal_name(std::string_view text);

/// The prefix written for a kind ("", "place:", "done:", "failed:", "timeout:").
const char* gate_prefix(GateKind kind);

}  // namespace cellnet::net
