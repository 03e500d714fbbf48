// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file What libcellnet_ipc_dds.so gives the program that loads it: the one library of cellnet that links Cyclone
/// DDS (and so libssl, libcrypto and iceoryx), opened by the runtime only when a cell asks for DDS (`split.transport:
/// dds`, `ros.topics`), so that no other command maps it. Built with the program and never by anyone else, so the
/// table passes C++ types; its version and size only catch a library left from another build.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/control_relay.hpp"
#include "cellnet/ipc/dds_settings.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/ipc/result.hpp"
#include "cellnet/ipc/ros_topics.hpp"

namespace cellnet::ipc {

/// The library's file, looked for in the program's own library directories (plugin_host/own_library.hpp).
inline constexpr const char* dds_library_file = "libcellnet_ipc_dds.so";
/// Its one exported symbol, cellnet_ipc_dds_library().
inline constexpr const char* dds_library_entry = "cellnet_ipc_dds_library";
/// Raised when a function of the table changes its signature; new functions go at the end.
inline constexpr std::uint32_t dds_library_version = 1;

/// The DDS parts a cell can ask for, each made by the library.
struct DdsLibrary {
  std::uint32_t version = dds_library_version;
  std::uint32_t size = sizeof(DdsLibrary);
  /// DdsGateTransport::open_for_part: controller `me` of `controllers` of `cell`'s gates over DDS.
  Result<std::unique_ptr<GateTransport>> (*open_gate_transport)(std::string_view cell,
                                                                std::vector<std::string> controllers, std::size_t me,
                                                                const DdsSettings& settings) = nullptr;
  /// DdsControlRelay::open: controller `me`'s end of the control relay, answering with `serve`.
  Result<std::unique_ptr<ControlRelay>> (*open_control_relay)(std::string_view cell,
                                                              const std::vector<std::string>& controllers,
                                                              std::size_t me, const DdsSettings& settings,
                                                              ControlRelay::Serve serve) = nullptr;
  /// DdsRosTopics::open: the ROS 2 topics of `places` of `cell`; `wake` is called when a signal arrives.
  Result<std::unique_ptr<RosTopics>> (*open_ros_topics)(std::string_view cell, const std::vector<std::string>& places,
                                                        const DdsSettings& settings,
                                                        std::function<void()> wake) = nullptr;
};

}  // namespace cellnet::ipc

/// The library's table (in libcellnet_ipc_dds.so only).
extern "C" const cellnet::ipc::DdsLibrary* cellnet_ipc_dds_library();
