// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a supervisor does with a command it restored from the journal once the device says what it knows.

#include <cstdint>
#include <string>

#include "cellnet/ipc/message.hpp"
#include "cellnet/plugin/device_abi.h"

namespace cellnet::runtime::detail {

/// The outcome for one restored command.
struct CommandVerdict {
  enum class Kind { KEEP_WAITING, DONE, FAILED, SEND_AGAIN } kind;
  std::string why;  ///< for the log
};

/// Decides about restored command `seq` from the device's answer: a command is sent again only when the device
/// never received it, and counted done only when the device says so; what cannot be known fails (failed:PLACE).
inline CommandVerdict judge_restored_command(std::uint64_t seq, const ipc::LastCommand& last) {
  using Kind = CommandVerdict::Kind;
  const std::string command = "command " + std::to_string(seq);
  if (last.first_attach) {
    return {Kind::FAILED, "is a new process and cannot say what became of " + command + ": it fails"};
  }
  if (last.seq < seq) return {Kind::SEND_AGAIN, "never received " + command + ": sent again"};
  if (last.seq > seq) {
    // Commands reach a device in order, so it received this one too; a device that runs several at once (the
    // mobile robot moves while it avoids obstacles) reports each as it ends, and the host sends its last ends
    // again to the one that takes over: wait for it.
    return {Kind::KEEP_WAITING, "received " + command + " before its last one (" + std::to_string(last.seq) +
                                    "): waiting for its status"};
  }
  switch (last.state) {
    case CELLNET_COMMAND_RUNNING:
      return {Kind::KEEP_WAITING, "is still running " + command};
    case CELLNET_COMMAND_DONE:
      return {Kind::DONE, "finished " + command + " meanwhile"};
    default:
      return {Kind::FAILED, "reports " + command + " failed"};
  }
}

}  // namespace cellnet::runtime::detail
