// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated feeder of raw parts: one input, part_ready, true while the world's feeder holds a part.

#include "cellnet/sim/world.hpp"
#include "digital_io.hpp"

namespace cellnet::machine {

/// A DigitalIo with the single input part_ready and no outputs.
class SimFeeder final : public DigitalIo {
 public:
  explicit SimFeeder(sim::World world) : world_(std::move(world)) {}
  [[nodiscard]] std::vector<std::string> inputs() const override { return {"part_ready"}; }
  [[nodiscard]] std::vector<std::string> outputs() const override { return {}; }
  bool set_output(const std::string& /*name*/, bool /*value*/) override { return false; }
  [[nodiscard]] std::optional<bool> input(const std::string& name) const override {
    if (name == "part_ready") return part_ready_;
    return std::nullopt;
  }
  void step(double /*now*/) override {
    part_ready_ = world_.update([](const sim::WorldState& s) { return s.feeder_parts > 0; });
  }

 private:
  sim::World world_;
  bool part_ready_ = false;
};

}  // namespace cellnet::machine
