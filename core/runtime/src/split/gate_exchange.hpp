// SPDX-License-Identifier: Apache-2.0
#pragma once
// One controller's end of a split cell's gate exchange: what it sends and what it applies, over a
// GateTransport.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "split/variable_handover.hpp"
#include "supervisor/gate_seam.hpp"

namespace cellnet::runtime::detail {

/// Sends the gates this controller owns as their values change and applies the ones it reads to its engine.
/// @note The engine thread only.
class GateExchange final : public GateSeam {
 public:
  /// Connects controller `me` of `plan`, running `net` (its part, compiled), through `transport`; `variables`
  /// (none: the cell has no variable under a mutex place) hands shared variables' values over.
  GateExchange(const SplitPlan& plan, std::size_t me, const net::CompiledNet& net,
               std::unique_ptr<ipc::GateTransport> transport, std::unique_ptr<VariableHandover> variables = nullptr);

  /// Sends every owned `place:` and status gate whose value changed since it was last sent (all of them the
  /// first time, and to a controller back after it was lost), then retries what the transport could not take.
  void publish(const engine::Engine& engine) override;
  /// Sends a signal of a device this controller hosts to the controllers that read it (`DEVICE.NAME`); false
  /// when none reads it.
  bool forward_device_signal(const std::string& name, bool value) override;
  void release_variable(int cell) override;
  /// Applies every waiting update: a mirror place's tokens, a signal's value, or a word of a shared variable's
  /// value. Returns how many.
  std::size_t apply(engine::Engine& engine) override;
  /// True when an update waits to be applied.
  [[nodiscard]] bool pending() const override { return transport_->pending(); }
  /// True when updates wait to be sent (the transport was full).
  [[nodiscard]] bool backlogged() const override { return backlogged_; }
  [[nodiscard]] std::uint64_t sent() const override { return transport_->sent(); }
  [[nodiscard]] std::uint64_t received() const override { return transport_->received(); }
  std::vector<std::string> take_lost() override { return transport_->take_lost(); }
  std::vector<std::string> take_rejoined() override;
  /// The controller this end belongs to.
  [[nodiscard]] const std::string& label() const override { return controller_; }
  void hold_sends(bool held) override;
  void rebind(const SplitPlan& plan, std::size_t me, const net::CompiledNet& net, const net::Net& whole) override;

 private:
  /// An owned gate some controller reads.
  struct Outgoing {
    std::uint32_t link;
    std::size_t to;
    bool place;           ///< `place:P` (else a status signal)
    std::uint32_t index;  ///< PlaceId or SignalId in this part's net
    int last = -1;        ///< the value sent last; -1 before the first
  };
  /// How an update to this controller lands: on a mirror place or a signal (-1: this part's net lacks it).
  struct Incoming {
    bool place = false;
    std::int64_t index = -1;
  };

  /// Binds the gates to controller `me` of `plan`, running `net`.
  void bind_gates(const SplitPlan& plan, std::size_t me, const net::CompiledNet& net);
  /// Sends every gate again: each owned one on the next publish(), each forwarded device signal now.
  void send_all_again();

  std::string controller_;
  std::vector<std::string> controllers_;  ///< every controller of the plan, by index
  std::unique_ptr<ipc::GateTransport> transport_;
  std::vector<Outgoing> outgoing_;
  std::map<std::string, std::vector<std::pair<std::uint32_t, std::size_t>>>
      device_signals_;              ///< name -> (link, to)
  std::vector<Incoming> incoming_;  ///< per link of the plan
  std::map<std::string, bool> forwarded_;  ///< each forwarded device signal's last value, for a rejoined reader
  std::unique_ptr<VariableHandover> variables_;
  bool backlogged_ = false;
  bool held_ = false;  ///< hold_sends: nothing new goes out
};

}  // namespace cellnet::runtime::detail
