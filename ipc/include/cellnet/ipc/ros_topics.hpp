// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A cell's topics for ROS 2 tools (issue 15 item 4): read-only marking, alarms and firings, and operator
/// signals in, as ROS 2's Cyclone RMW writes them (ROS names and types, plain XCDR1), so `ros2 topic echo` sees
/// a running cell without cellnet installed. The names, and the interface a cell uses (RosTopics); DdsRosTopics
/// (dds_ros_topics.hpp, in libcellnet_ipc_dds.so) carries them.

#include <cstddef>
#include <string>
#include <string_view>

namespace cellnet::ipc {

/// `name` as one token of a ROS 2 name: letters and digits kept, every run of other characters (and of '_')
/// one '_', an `n` before a leading digit; so `arm-1.busy` is `arm_1_busy`. Two names may give one token.
std::string ros_name_token(std::string_view name);
/// The DDS name every topic of `cell` starts with: `rt/cellnet/CELL` (ROS 2 namespace `/cellnet/CELL`).
std::string ros_topic_root(std::string_view cell);
/// The DDS topic (ROS 2 topic `/cellnet/CELL/marking/PLACE`) of place `place`'s marking: `rt/cellnet/CELL/marking/PLACE`.
std::string ros_marking_topic(std::string_view cell, std::string_view place);
/// The DDS topic of a cell's alarms, one JSON line each: `rt/cellnet/CELL/alarms`.
std::string ros_alarms_topic(std::string_view cell);
/// The DDS topic of a cell's firings, one JSON line each: `rt/cellnet/CELL/firings`.
std::string ros_firings_topic(std::string_view cell);
/// The DDS topic operator signals come in on, `NAME=VALUE` each: `rt/cellnet/CELL/signal`.
std::string ros_signal_topic(std::string_view cell);
/// The ROS 2 type names the topics carry.
inline constexpr std::string_view ros_bool_type = "std_msgs::msg::dds_::Bool_";
inline constexpr std::string_view ros_string_type = "std_msgs::msg::dds_::String_";

/// One controller's ROS 2 topics, as a cell uses them: its places' marking, its alarms and firings out, operator
/// signals in.
class RosTopics {
 public:
  virtual ~RosTopics() = default;
  /// Writes place `place`'s marking (its index in the cell's places); false when it was refused.
  /// @note Engine thread; never blocks.
  virtual bool publish_marking(std::size_t place, bool marked) = 0;
  /// Writes one JSON line to the alarms topic; false when it was refused.
  virtual bool publish_alarm(const std::string& line) = 0;
  /// Writes one JSON line to the firings topic; false when it was refused.
  virtual bool publish_firing(const std::string& line) = 0;
  /// The next signal text that came in (`NAME=VALUE`, as written); false when none waits.
  /// @note Any thread; does not block.
  virtual bool take_signal(std::string& text) = 0;
  /// True when a signal waits.
  [[nodiscard]] virtual bool pending() const = 0;
};

}  // namespace cellnet::ipc
