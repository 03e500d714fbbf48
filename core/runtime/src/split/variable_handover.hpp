// SPDX-License-Identifier: Apache-2.0
#pragma once
// The shared variables under mutex places (paper Fig. 18) across machines: a released value travels among the
// gate messages, ahead of the ones that let another controller take the mutex, so the next holder reads it.

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <utility>
#include <vector>

#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/ipc/layout.hpp"
#include "cellnet/net/net.hpp"
#include "cellnet/runtime/split_plan.hpp"

namespace cellnet::runtime::detail {

/// One controller's end of the value hand-over. A value goes as gate messages on links of their own (the top
/// bit set): its hand-over number, then its 32-bit words. The releasing controller sends it to the controller
/// that owns the mutex place (each controller's transport keeps its order to a receiver), which stores it and,
/// before anything else it sends, passes it on to every other controller: every transition that takes the
/// mutex needs the owner's gates, which come after the value. A table stores a value only with a hand-over
/// number above its own, so one that comes late (or to controllers that share a machine's table) changes
/// nothing.
/// @note The engine thread only.
class VariableHandover {
 public:
  /// A gate update addressed to a controller (its index in the split plan).
  using Message = std::pair<std::size_t, ipc::GateUpdate>;
  /// A variable under a mutex place: its cell in the table and the controller that owns the mutex place.
  struct Guarded {
    int cell = 0;
    std::size_t owner = 0;
  };

  /// Controller `me` of `controllers`, with `table` (this machine's) and the variables `guarded`.
  VariableHandover(std::size_t me, std::size_t controllers, ipc::CellVariables& table, std::vector<Guarded> guarded);

  /// A split cell's reload bound the gates to a new plan: from now on the variables `guarded` (of the new net)
  /// are handed over, controller `me` of `controllers`. A variable kept keeps its table cell, so its value,
  /// hand-over number and holder; one the new net dropped is no longer handed over; a new one starts at
  /// hand-over 0 as a fresh net's does.
  /// @note Only while sends are held and nothing is in flight (no value is half received).
  void rebind(std::size_t me, std::size_t controllers, std::vector<Guarded> guarded);
  /// The table the values are stored in (this machine's).
  [[nodiscard]] ipc::CellVariables& table() { return table_; }

  /// `cell` was released here (its V transition fired): counts the hand-over and returns the messages that carry
  /// the value (none when the variable has no mutex place or the split one controller).
  std::vector<Message> release(int cell);
  /// True when `update` is a word of a value (false: a gate). A value complete is stored in the table if newer;
  /// the owner of its mutex place appends to `forward` the messages that pass it on.
  bool take(const ipc::GateUpdate& update, std::vector<Message>& forward);

  /// The top bit marks a value's link; the plan's gate links are far below it.
  static constexpr std::uint32_t value_link = 0x80000000U;

 private:
  [[nodiscard]] const Guarded* guarded(int cell) const;
  static std::vector<Message> messages(std::size_t from, int cell, std::uint64_t handovers,
                                       std::span<const std::byte> value, std::size_t to);

  std::size_t me_;
  std::size_t controllers_;
  ipc::CellVariables& table_;
  std::vector<Guarded> guarded_;
  /// A value being received, per (sender, cell): its hand-over number, then its words.
  std::map<std::pair<std::size_t, int>, std::vector<std::uint32_t>> arriving_;
};

/// The variables of `whole` under mutex places that `table` holds, each with the controller of `plan` that owns
/// its mutex place (the part whose own place it is, by name).
std::vector<VariableHandover::Guarded> guarded_variables(const net::Net& whole, const SplitPlan& plan,
                                                         const ipc::CellVariables& table);

}  // namespace cellnet::runtime::detail
