// SPDX-License-Identifier: Apache-2.0
// libcellnet_ipc_dds.so's table: the DDS classes' factories behind the interfaces the runtime knows.
#include "cellnet/ipc/dds_library.hpp"

#include <utility>

#include "cellnet/ipc/dds_control_relay.hpp"
#include "cellnet/ipc/dds_gate_transport.hpp"
#include "cellnet/ipc/dds_ros_topics.hpp"

namespace cellnet::ipc {
namespace {

/// A factory's result as the interface's.
template <typename Interface, typename Concrete>
Result<std::unique_ptr<Interface>> as_interface(Result<std::unique_ptr<Concrete>> made) {
  if (!made) return made.error();
  return std::unique_ptr<Interface>(std::move(made).value());
}

Result<std::unique_ptr<GateTransport>> open_gate_transport(std::string_view cell, std::vector<std::string> controllers,
                                                           std::size_t me, const DdsSettings& settings) {
  return as_interface<GateTransport>(DdsGateTransport::open_for_part(cell, std::move(controllers), me, settings));
}

Result<std::unique_ptr<ControlRelay>> open_control_relay(std::string_view cell,
                                                         const std::vector<std::string>& controllers, std::size_t me,
                                                         const DdsSettings& settings, ControlRelay::Serve serve) {
  return as_interface<ControlRelay>(DdsControlRelay::open(cell, controllers, me, settings, std::move(serve)));
}

Result<std::unique_ptr<RosTopics>> open_ros_topics(std::string_view cell, const std::vector<std::string>& places,
                                                   const DdsSettings& settings, std::function<void()> wake) {
  return as_interface<RosTopics>(DdsRosTopics::open(cell, places, settings, std::move(wake)));
}

}  // namespace
}  // namespace cellnet::ipc

extern "C" __attribute__((visibility("default"))) const cellnet::ipc::DdsLibrary* cellnet_ipc_dds_library() {
  static const cellnet::ipc::DdsLibrary table{
      cellnet::ipc::dds_library_version, sizeof(cellnet::ipc::DdsLibrary), cellnet::ipc::open_gate_transport,
      cellnet::ipc::open_control_relay, cellnet::ipc::open_ros_topics};
  return &table;
}
