// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A cell's ROS 2 topics over Cyclone DDS (ros_topics.hpp has their names). Cyclone's headers stay inside
/// src/; the code is in libcellnet_ipc_dds.so (dds_library.hpp).

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/dds_settings.hpp"
#include "cellnet/ipc/result.hpp"
#include "cellnet/ipc/ros_topics.hpp"

namespace cellnet::ipc {

/// One controller's ROS 2 topics: a `std_msgs/msg/Bool` writer per place (reliable, transient-local, keep-last
/// 1: a late `ros2 topic echo` still gets the marking), `std_msgs/msg/String` writers of alarms and firings
/// (reliable, volatile, keep-last 10: ROS 2's default), and a `std_msgs/msg/String` reader of signals (reliable,
/// volatile, keep-last 10). Every writer and reader is XCDR1 only, and its type carries no XTypes information,
/// as ROS 2's Cyclone RMW makes them; matching is by the ROS type name.
class DdsRosTopics final : public RosTopics {
 public:
  /// Joins `settings.domain` and makes the topics of `places` of `cell`; `wake` is called (on a DDS thread) when
  /// a signal arrives. Refused when two places give one topic name.
  /// @note Blocks only to create the DDS entities.
  static Result<std::unique_ptr<DdsRosTopics>> open(std::string_view cell, const std::vector<std::string>& places,
                                                    const DdsSettings& settings, std::function<void()> wake);
  ~DdsRosTopics() override;
  DdsRosTopics(const DdsRosTopics&) = delete;
  DdsRosTopics& operator=(const DdsRosTopics&) = delete;

  /// @note publish_marking never blocks (the writers are keep-last).
  bool publish_marking(std::size_t place, bool marked) override;
  bool publish_alarm(const std::string& line) override;
  bool publish_firing(const std::string& line) override;
  bool take_signal(std::string& text) override;
  [[nodiscard]] bool pending() const override { return inbox_size_.load(std::memory_order_acquire) > 0; }

  struct Entities;

 private:
  DdsRosTopics();
  void on_signal();
  friend struct RosCallbacks;

  std::unique_ptr<Entities> dds_;
  // Filled by the DDS listener thread, emptied by the engine thread.
  std::mutex inbox_mutex_;
  std::deque<std::string> inbox_;
  std::atomic<std::size_t> inbox_size_{0};
};

}  // namespace cellnet::ipc
