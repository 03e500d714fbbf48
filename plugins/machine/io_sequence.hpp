// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a machine command does, written as a sequence of output writes and input waits, the way a
// machine's interface is described by its builder: "CHUCK: chuck_close=1; wait chuck_closed".

#include <optional>
#include <string>
#include <vector>

namespace cellnet::machine {

/// One step: drive an output, or wait until an input has a value.
struct IoStep {
  enum class Kind { SET, WAIT } kind = Kind::SET;
  std::string signal;
  bool value = true;
};

/// Parses `set OUT=V` / `OUT=V` and `wait IN` / `wait IN=V` steps separated by `;` or `,` (V is 0 or 1);
/// nullopt with `error` set on a malformed step.
std::optional<std::vector<IoStep>> parse_io_sequence(const std::string& text, std::string& error);

}  // namespace cellnet::machine
