// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one Cyclone DDS domain per domain id a process makes (with its configuration), shared by the gate
// transport and the ROS 2 topics of the same process.

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "cellnet/ipc/dds_gate_transport.hpp"
#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc::detail {

/// A DDS return code as our error: `what: Cyclone's text`.
Error dds_error(const std::string& what, dds_return_t rc);

/// Creates domain `settings.domain` with its configuration (`settings.config_file`, else the loopback-only one)
/// unless this process already made it; counts one more user of it. The first user's configuration holds.
/// @note Thread-safe; blocks only to create the domain.
Result<bool> join_dds_domain(const DdsSettings& settings);

/// One user of `domain` less; the last one deletes the domain, so Cyclone stops its threads (a process that
/// forks later, a test, gives its child a clean start).
void leave_dds_domain(std::uint32_t domain);

}  // namespace cellnet::ipc::detail
