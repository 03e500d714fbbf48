// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A device sample's values handed to the derived signals that compare them (the paper's sensing
/// function), the same way for a live cell, the simulator and a replay.

#include <span>
#include <string>

#include "cellnet/engine/engine.hpp"

namespace cellnet::engine {

/// Sets, for each `NAME[K]` the net's derived signals compare, its value K from `values` (`name` is
/// `DEVICE.SAMPLE`); a K beyond the values given keeps its last value. Returns the number of values set (0 when
/// no derived signal compares the sample).
/// @note real-time safe: no allocation; call it on the engine's thread.
std::size_t feed_sample(Engine& engine, const std::string& name, std::span<const double> values) noexcept;

}  // namespace cellnet::engine
