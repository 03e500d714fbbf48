#include "cellnet/hand/slip_fault.hpp"

#include <cstdlib>

namespace cellnet::hand {

bool read_slip_part(const plugin::Params& params, std::uint32_t& out, std::string& error) {
  for (const char* key : {"world.slip_part", "fault.slip_part"}) {  // the device's own key wins
    const auto it = params.find(key);
    if (it == params.end()) continue;
    char* end = nullptr;
    const unsigned long v = std::strtoul(it->second.c_str(), &end, 10);
    if (it->second.empty() || *end != '\0' || it->second[0] == '-' || v > 1000000) {
      error = std::string("`") + key + "` must be a part id (a whole number), not '" + it->second + "'";
      return false;
    }
    out = static_cast<std::uint32_t>(v);
  }
  return true;
}

}  // namespace cellnet::hand
