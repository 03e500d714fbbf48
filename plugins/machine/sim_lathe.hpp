// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated machining station: a lathe with a power chuck behind digital I/O.
//   outputs: chuck_close (1 close the jaws, 0 open them), cycle_start (rising edge starts the program)
//   inputs:  chuck_closed, chuck_open, part_in_chuck, cycle_running, cycle_done
// The jaws take `chuck_s` to move; closing them takes a raw part from the world's feeder (the robot put
// it in). A cycle starts only with the chuck closed on a part and takes `cycle_s`; cycle_done stays up
// until cycle_start falls. Opening the chuck after a cycle puts the machined part on the station table,
// where the camera sees it.

#include <map>

#include "cellnet/sim/world.hpp"
#include "digital_io.hpp"

namespace cellnet::machine {

/// The lathe's cycle and chuck times, cell seconds.
struct LatheTimes {
  double chuck_s = 0.5;
  double cycle_s = 8.0;
};

/// A DigitalIo that emulates the lathe and its chuck against the simulated world.
class SimLathe final : public DigitalIo {
 public:
  SimLathe(sim::World world, LatheTimes times);
  [[nodiscard]] std::vector<std::string> inputs() const override;
  [[nodiscard]] std::vector<std::string> outputs() const override { return {"chuck_close", "cycle_start"}; }
  bool set_output(const std::string& name, bool value) override;
  [[nodiscard]] std::optional<bool> input(const std::string& name) const override;
  void step(double now) override;

 private:
  void chuck_moved();
  void cycle_ended();

  sim::World world_;
  LatheTimes times_;
  double now_ = 0;
  bool chuck_close_ = false;
  bool cycle_start_ = false;
  bool jaws_closed_ = false;   ///< where the jaws are (or were, while moving)
  double jaws_due_ = -1;       ///< when moving jaws arrive; < 0 when at rest
  bool part_in_chuck_ = false;
  bool part_machined_ = false;
  double cycle_due_ = -1;      ///< when the running cycle ends; < 0 when none runs
  bool cycle_done_ = false;
};

}  // namespace cellnet::machine
