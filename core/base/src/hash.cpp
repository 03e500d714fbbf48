// SPDX-License-Identifier: Apache-2.0
// The text form of a hash.
#include "cellnet/base/hash.hpp"

#include <cstdio>

namespace cellnet::base {

std::string to_hex(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace cellnet::base
