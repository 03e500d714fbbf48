// SPDX-License-Identifier: Apache-2.0
#include "cellnet/robot_language/problem.hpp"

namespace cellnet::robot {

std::string format(const std::vector<Problem>& problems) {
  std::string out;
  for (const auto& p : problems) out += base::format(p) + "\n";
  return out;
}

}  // namespace cellnet::robot
