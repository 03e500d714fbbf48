// SPDX-License-Identifier: Apache-2.0
#pragma once
// The machine device's seam: a machine's digital inputs and outputs. The simulation backends (SimLathe,
// SimFeeder) emulate a machining station behind it; a real backend (a fieldbus coupler, a PLC's I/O image,
// GPIO lines) implements the same five functions and nothing above it changes.

#include <optional>
#include <string>
#include <vector>

namespace cellnet::machine {

/// A set of named digital outputs and inputs.
class DigitalIo {
 public:
  virtual ~DigitalIo() = default;
  /// Names of the inputs, which the device raises as signals DEVICE.NAME.
  [[nodiscard]] virtual std::vector<std::string> inputs() const = 0;
  /// Names of the outputs, which commands drive.
  [[nodiscard]] virtual std::vector<std::string> outputs() const = 0;
  /// Drives output `name`; false when there is no such output.
  virtual bool set_output(const std::string& name, bool value) = 0;
  /// Reads input `name`; nullopt when there is no such input.
  [[nodiscard]] virtual std::optional<bool> input(const std::string& name) const = 0;
  /// Advances the I/O to cell time `now` (the simulation's physics; a real backend refreshes its image).
  virtual void step(double now) = 0;
  /// Whether the inputs reflect every output set so far (a fieldbus reads them one poll after a write).
  [[nodiscard]] virtual bool settled() const { return true; }
};

}  // namespace cellnet::machine
