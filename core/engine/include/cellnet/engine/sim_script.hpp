// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The signals script of `cellnet sim`: timed signal changes and automatic command end statuses.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/engine/engine.hpp"

namespace cellnet::engine {

/// `at T set|clear SIGNAL`, `at T choose TRANSITION`, `at T ack ALARM`, `at T status PLACE done|failed`,
/// `at T sample DEVICE.SAMPLE V0 [V1 ...]` (a device's sample, as derived signals compare it).
struct TimedAction {
  enum class Kind { SET, CLEAR, CHOOSE, ACK, STATUS, SAMPLE };
  Kind kind;
  double at;
  std::string name;
  CommandStatus status = CommandStatus::DONE;
  base::SourceLocation where;
  std::vector<double> values;  ///< SAMPLE: the sample's values
};

/// Which commands a rule applies to: `*`, `DEVICE`, `DEVICE.COMMAND` or `place:PLACE` (most specific wins).
struct CommandPattern {
  std::string text;
  /// Specificity: 0 for `*`, 1 device, 2 device.command, 3 place; -1 when it does not match.
  [[nodiscard]] int match(const std::string& device, const std::string& command, const std::string& place) const;
};

/// `auto PATTERN DELAY [done|failed]` (the command ends after DELAY seconds) or `never PATTERN`.
struct AutoStatus {
  CommandPattern pattern;
  std::optional<double> delay;  ///< nullopt for `never`
  CommandStatus status = CommandStatus::DONE;
  base::SourceLocation where;
};

/// `on PATTERN [#N] set|clear SIGNAL`: when the Nth matching command is sent (every one without #N).
struct CommandTrigger {
  CommandPattern pattern;
  std::uint64_t nth = 0;
  bool set = true;
  std::string signal;
  base::SourceLocation where;
};

/// A whole script.
struct SimScript {
  std::vector<TimedAction> timed;
  std::vector<AutoStatus> autos;
  std::vector<CommandTrigger> triggers;
};

/// A script, when it parsed, and every problem found (FILE:LINE:COL).
struct SimScriptResult {
  SimScript script;
  base::Diagnostics diagnostics;
};

/// Parses script text; `file` names it in messages.
SimScriptResult parse_sim_script(std::string_view text, const std::string& file);
/// Reads and parses a script file.
SimScriptResult read_sim_script(const std::string& path);
/// Checks the names a script uses against a net (unknown signals, transitions, places).
base::Diagnostics check_sim_script(const SimScript& script, const net::CompiledNet& net);

}  // namespace cellnet::engine
