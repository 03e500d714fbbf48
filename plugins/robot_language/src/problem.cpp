#include "cellnet/robot_language/problem.hpp"

namespace cellnet::robot {

std::string format(const Problem& problem) {
  std::string out = problem.file;
  if (problem.line > 0) {
    out += ":" + std::to_string(problem.line);
    if (problem.column > 0) out += ":" + std::to_string(problem.column);
  }
  return out + ": " + problem.message;
}

std::string format(const std::vector<Problem>& problems) {
  std::string out;
  for (const auto& p : problems) out += format(p) + "\n";
  return out;
}

}  // namespace cellnet::robot
