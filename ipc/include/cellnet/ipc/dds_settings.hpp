// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Where a split cell's controllers (or a cell's ROS 2 topics) meet over DDS: a plain value, so that code
/// which only passes it on does not need Cyclone DDS loaded (dds_library.hpp).

#include <chrono>
#include <cstdint>
#include <string>

namespace cellnet::ipc {

/// Where a split cell's controllers meet: the DDS domain, the Cyclone configuration, the liveliness lease.
struct DdsSettings {
  std::uint32_t domain = 0;  ///< DDS domain id (0 to 230)
  /// A Cyclone configuration file; empty for the project's loopback-only one (dds_loopback_config()).
  std::string config_file;
  std::chrono::milliseconds lease{1000};  ///< a controller silent this long is lost (`split.lease_s`)
};

}  // namespace cellnet::ipc
