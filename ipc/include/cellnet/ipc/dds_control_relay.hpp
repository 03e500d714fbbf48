// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Control requests between the parts of a split cell started one by one (`--part C --transport dds`,
/// no launcher, maybe on several machines): a part asks another over DDS what it would ask its control
/// socket, and gets the same answer object. The reload of such a cell goes this way (README "Reload of a
/// split cell"). Cyclone's headers stay inside src/.

#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/control_relay.hpp"
#include "cellnet/ipc/dds_gate_transport.hpp"
#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc {

/// The DDS topic that carries control requests to `controller` of `cell`: `cellnet/CELL/control/CONTROLLER`.
std::string dds_control_topic(std::string_view cell, std::string_view controller);
/// The DDS topic that carries the answers to `controller`'s requests:
/// `cellnet/CELL/control_reply/CONTROLLER`.
std::string dds_control_reply_topic(std::string_view cell, std::string_view controller);

/// One controller's end of the control relay: a reader of the requests to it and of the answers to its own
/// requests, a writer of each to every other controller (all reliable, keep-all, volatile: a request is only
/// written to a reader already matched, and one lost with its controller is a timeout). Each message is a
/// JSON text in a `std_msgs::msg::dds_::String_`: {"id", "from", "request"} and {"id", "from", "answer"}.
class DdsControlRelay final : public ControlRelay {
 public:
  /// Joins `settings.domain` as controller `me` of `controllers` of `cell`; requests that come in are
  /// answered by `serve`, one at a time, on a thread of the relay's own (so a slow one holds no DDS thread).
  /// @note Blocks only to create the DDS entities.
  static Result<std::unique_ptr<DdsControlRelay>> open(std::string_view cell,
                                                       const std::vector<std::string>& controllers,
                                                       std::size_t me, const DdsSettings& settings,
                                                       Serve serve);
  ~DdsControlRelay() override;
  DdsControlRelay(const DdsControlRelay&) = delete;
  DdsControlRelay& operator=(const DdsControlRelay&) = delete;

  /// Sends `request` to controller `to` (an index of `controllers`, not `me`) and waits up to `limit` for its
  /// answer. Refused (TIMEOUT) when no answer came, and at once (NO_SUCH_CELL) when no reader of `to` is
  /// matched: that controller is not up, or lost.
  /// @note Any thread, several at once; blocks up to `limit`.
  Result<nlohmann::json> request(std::size_t to, const nlohmann::json& request,
                                 std::chrono::milliseconds limit) override;

  /// Sends `request` to controller `to` without waiting for its answer (which is dropped); false when no
  /// reader of `to` is matched or DDS refused the write.
  /// @note Any thread; does not wait for the other side (a write blocks only while DDS's history is full).
  bool tell(std::size_t to, const nlohmann::json& request) override;

  struct State;

 private:
  DdsControlRelay();
  friend struct RelayCallbacks;

  std::unique_ptr<State> state_;
};

}  // namespace cellnet::ipc
