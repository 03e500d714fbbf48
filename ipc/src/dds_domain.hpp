// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one Cyclone DDS domain per domain id a process makes (with its configuration), shared by the gate
// transport and the ROS 2 topics of the same process, and the participant each of them has in it.

#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "cellnet/ipc/dds_gate_transport.hpp"
#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc::detail {

/// A DDS return code as our error: `what: Cyclone's text`.
Error dds_error(const std::string& what, dds_return_t rc);

/// The topic of `kind` (gates, alive, control, ...) of `controller` of `cell`: `cellnet/CELL/KIND/CONTROLLER`.
std::string cell_topic(std::string_view cell, std::string_view kind, std::string_view controller);

/// One participant of this process in a DDS domain. open() joins the domain (made once per process and domain
/// id, with the first user's configuration: `settings.config_file`, else the loopback-only one) and creates the
/// participant; close() (or the destructor) deletes it, which deletes every entity under it and waits for a
/// listener that is running, and then leaves the domain: the last user deletes it, so Cyclone stops its threads
/// (a process that forks later, a test, gives its child a clean start). The object that joined is the one that
/// leaves.
/// @note Not thread-safe; open() blocks while the domain is created.
class DdsParticipant {
 public:
  DdsParticipant() = default;
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;
  ~DdsParticipant() { close(); }

  /// Joins domain `settings.domain` and creates a participant in it (once).
  Result<bool> open(const DdsSettings& settings);
  /// Deletes the participant and leaves the domain; nothing when not open.
  void close() noexcept;
  /// The participant (0 before open()).
  [[nodiscard]] dds_entity_t entity() const { return participant_; }
  /// A writer (or, with `writer` false, a reader with `listener`) of topic `name` of `type` under this
  /// participant, with `qos`; the error names the topic.
  Result<dds_entity_t> endpoint(bool writer, const dds_topic_descriptor_t& type, const std::string& name,
                                const dds_qos_t* qos, const dds_listener_t* listener) const;

 private:
  bool joined_ = false;  ///< counted among the users of the process's DDS domain
  std::uint32_t domain_ = 0;
  dds_entity_t participant_ = 0;
};

}  // namespace cellnet::ipc::detail
