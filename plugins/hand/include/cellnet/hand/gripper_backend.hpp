// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The seam between the hand device and a gripper: the simulation (SimGripper, on the cell's simulated
/// world) or a real one (a driver for the gripper's serial line or fieldbus implements GripperBackend).

#include <cstdint>
#include <memory>
#include <string>

#include "cellnet/hand/hand_model.hpp"
#include "cellnet/plugin/device.hpp"

namespace cellnet::hand {

/// What the gripper says after a step.
struct GripperState {
  bool holding = false;        ///< an object is between the fingers and held
  double slip = 0;             ///< the slippage signal (above 0: it slides out)
  double force_n = 0;          ///< grip force
  double opening_mm = 0;       ///< finger opening
  bool settled = true;         ///< the last command's motion is over
  std::string failure;         ///< why the last command failed; "" when it did not
  std::uint32_t dropped = 0;   ///< set once when a held object slipped out (a part id, or 1 for a real gripper)
};

/// A gripper the hand device commands: OPEN, CLOSE, GRASP, RELEASE, and a step at the host's rate.
class GripperBackend {
 public:
  virtual ~GripperBackend() = default;
  /// Opens the fingers; "" when accepted, else why it is refused.
  virtual std::string open() = 0;
  /// Closes lightly.
  virtual void close() = 0;
  /// Closes and raises the force, up to `max_force_n`, until nothing slips.
  virtual void grasp(double max_force_n) = 0;
  /// Opens once the held object touches a surface (the slippage signal turns negative); "" when accepted.
  virtual std::string arm_release() = 0;
  /// Advances by `dt` seconds and says what the gripper does now.
  virtual GripperState step(double dt) = 0;
  /// True while the gripper needs stepping without a command (it holds something that may slip).
  [[nodiscard]] virtual bool needs_stepping() const = 0;
};

/// The simulation backend: the hand model gripping the simulated world's parts where the arm put the fingers.
/// Attaches to the world named in `params` (`cell`, `world.*`); nullptr with `error` set when refused.
std::unique_ptr<GripperBackend> make_sim_gripper(const plugin::Params& params, const HandParams& hand,
                                                 std::uint32_t slip_part, std::string& error);

}  // namespace cellnet::hand
