// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The slip fault scenario's parameter, read alike by the arm and the hand devices.

#include <cstdint>
#include <span>

#include "cellnet/plugin/params.hpp"

namespace cellnet::hand {

/// The declarations of `fault.slip_part` and of the cell-wide `world.slip_part`.
std::span<const plugin::ParamSpec> slip_parameters();

/// The id of the part that slips from the hand during transport, 0 for none: `fault.slip_part`, else
/// `world.slip_part` (values read against slip_parameters()).
std::uint32_t read_slip_part(const plugin::ParamValues& values);

}  // namespace cellnet::hand
