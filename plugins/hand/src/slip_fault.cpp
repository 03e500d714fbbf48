// SPDX-License-Identifier: Apache-2.0
#include "cellnet/hand/slip_fault.hpp"

namespace cellnet::hand {

std::span<const plugin::ParamSpec> slip_parameters() {
  using plugin::ParamType;
  static const plugin::ParamSpec table[] = {
      {.name = "fault.slip_part", .type = ParamType::INTEGER,
       .help = "id of the part that slips from the hand during transport (0: none)", .min = 0, .max = 1e6},
      {.name = "world.slip_part", .type = ParamType::INTEGER,
       .help = "the same for the whole cell (from `world:`; the device's own key wins)", .min = 0, .max = 1e6},
  };
  return table;
}

std::uint32_t read_slip_part(const plugin::ParamValues& values) {
  for (const char* key : {"fault.slip_part", "world.slip_part"}) {
    if (values.has(key)) return static_cast<std::uint32_t>(values.integer(key));
  }
  return 0;
}

}  // namespace cellnet::hand
