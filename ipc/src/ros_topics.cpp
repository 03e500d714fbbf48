// SPDX-License-Identifier: Apache-2.0
// The ROS 2 names of a cell's topics, as ROS 2's Cyclone RMW (rmw_cyclonedds) names its own: `rt/` + the ROS
// name. Plain text, so a cell that only names them (its log line) needs no DDS.
#include "cellnet/ipc/ros_topics.hpp"

#include <cctype>

namespace cellnet::ipc {

std::string ros_name_token(std::string_view name) {
  std::string token;
  for (const char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) != 0) {
      token += c;
    } else if (!token.empty() && token.back() != '_') {
      token += '_';
    }
  }
  if (token.empty() || std::isdigit(static_cast<unsigned char>(token.front())) != 0) token.insert(0, "n");
  return token;
}

std::string ros_topic_root(std::string_view cell) { return "rt/cellnet/" + ros_name_token(cell); }

std::string ros_marking_topic(std::string_view cell, std::string_view place) {
  return ros_topic_root(cell) + "/marking/" + ros_name_token(place);
}

std::string ros_alarms_topic(std::string_view cell) { return ros_topic_root(cell) + "/alarms"; }

std::string ros_firings_topic(std::string_view cell) { return ros_topic_root(cell) + "/firings"; }

std::string ros_signal_topic(std::string_view cell) { return ros_topic_root(cell) + "/signal"; }

}  // namespace cellnet::ipc
