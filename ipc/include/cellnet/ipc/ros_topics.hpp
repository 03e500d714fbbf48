// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A cell's topics for ROS 2 tools (issue 15 item 4): read-only marking, alarms and firings, and operator
/// signals in, as ROS 2's Cyclone RMW writes them (ROS names and types, plain XCDR1), so `ros2 topic echo` sees
/// a running cell without cellnet installed. Cyclone's headers stay inside src/.

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/dds_gate_transport.hpp"
#include "cellnet/ipc/result.hpp"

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

/// One controller's ROS 2 topics: a `std_msgs/msg/Bool` writer per place (reliable, transient-local, keep-last
/// 1: a late `ros2 topic echo` still gets the marking), `std_msgs/msg/String` writers of alarms and firings
/// (reliable, volatile, keep-last 10: ROS 2's default), and a `std_msgs/msg/String` reader of signals (reliable,
/// volatile, keep-last 10). Every writer and reader is XCDR1 only, and its type carries no XTypes information,
/// as ROS 2's Cyclone RMW makes them; matching is by the ROS type name.
class RosTopics {
 public:
  /// Joins `settings.domain` and makes the topics of `places` of `cell`; `wake` is called (on a DDS thread) when
  /// a signal arrives. Refused when two places give one topic name.
  /// @note Blocks only to create the DDS entities.
  static Result<std::unique_ptr<RosTopics>> open(std::string_view cell, const std::vector<std::string>& places,
                                                 const DdsSettings& settings, std::function<void()> wake);
  ~RosTopics();
  RosTopics(const RosTopics&) = delete;
  RosTopics& operator=(const RosTopics&) = delete;

  /// Writes place `place`'s marking (its index in `places`); false when DDS refused it.
  /// @note Engine thread; never blocks (the writers are keep-last).
  bool publish_marking(std::size_t place, bool marked);
  /// Writes one JSON line to the alarms topic; false when DDS refused it.
  bool publish_alarm(const std::string& line);
  /// Writes one JSON line to the firings topic; false when DDS refused it.
  bool publish_firing(const std::string& line);
  /// The next signal text that came in (`NAME=VALUE`, as written); false when none waits.
  /// @note Any thread; does not block.
  bool take_signal(std::string& text);
  /// True when a signal waits.
  [[nodiscard]] bool pending() const { return inbox_size_.load(std::memory_order_acquire) > 0; }

  struct Entities;

 private:
  RosTopics();
  void on_signal();
  friend struct RosCallbacks;

  std::unique_ptr<Entities> dds_;
  // Filled by the DDS listener thread, emptied by the engine thread.
  std::mutex inbox_mutex_;
  std::deque<std::string> inbox_;
  std::atomic<std::size_t> inbox_size_{0};
};

}  // namespace cellnet::ipc
