// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Control requests between the parts of a split cell started one by one (`--part C --transport dds`, no
/// launcher): the interface a part uses, so that it does not name DDS (DdsControlRelay, dds_control_relay.hpp,
/// is the one that carries them, from libcellnet_ipc_dds.so).

#include <chrono>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>

#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc {

/// One controller's end of the control relay: it asks the other controllers what it would ask their control
/// sockets, and answers what they ask it.
class ControlRelay {
 public:
  /// Answers one request (a control socket's {"verb", "args"}) with a control socket's answer object.
  using Serve = std::function<nlohmann::json(const nlohmann::json& request)>;

  virtual ~ControlRelay() = default;

  /// Sends `request` to controller `to` (an index of the cell's controllers, not this one) and waits up to
  /// `limit` for its answer. Refused (TIMEOUT) when no answer came, and at once (NO_SUCH_CELL) when `to` is not up.
  /// @note Any thread, several at once; blocks up to `limit`.
  virtual Result<nlohmann::json> request(std::size_t to, const nlohmann::json& request,
                                         std::chrono::milliseconds limit) = 0;

  /// Sends `request` to controller `to` without waiting for its answer (which is dropped); false when `to` is not
  /// up or the write was refused.
  /// @note Any thread; does not wait for the other side.
  virtual bool tell(std::size_t to, const nlohmann::json& request) = 0;
};

}  // namespace cellnet::ipc
