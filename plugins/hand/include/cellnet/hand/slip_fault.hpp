#pragma once
/// @file The slip fault scenario's parameter, read alike by the arm and the hand devices.

#include <cstdint>
#include <string>

#include "cellnet/plugin/device.hpp"

namespace cellnet::hand {

/// Reads `fault.slip_part` (or the cell-wide `world.slip_part`): the id of the part that slips from
/// the hand during transport, 0 for none. False with `error` set when it is not a whole number.
bool read_slip_part(const plugin::Params& params, std::uint32_t& out, std::string& error);

}  // namespace cellnet::hand
