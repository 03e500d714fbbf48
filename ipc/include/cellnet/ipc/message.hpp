// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Typed messages between engine and devices, their wire layout, and a decoder that refuses bad ones.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "cellnet/ipc/spsc_ring.hpp"

namespace cellnet::ipc {

/// The kinds of message on an endpoint's rings.
enum class MessageType : std::uint16_t {
  COMMAND = 1,    ///< engine -> device: run a subtask with its program and position files
  STATUS = 2,     ///< device -> engine: a command is done, failed, or progressing
  SIGNAL = 3,     ///< either way: a gate signal changed (boolean or number)
  SAMPLE = 4,     ///< device -> engine: named values (sensor readings, `summary.*` reports), for tracing
  // 5 was HEARTBEAT, never sent (a device beats in its EndpointRecord); a frame of type 5 is refused.
  LAST_COMMAND = 6,      ///< device -> engine: what the device knows of its last command (asked after an attach)
  STOP = 7,              ///< engine -> device: stop all motion now (emergency stop, alarm handling)
  ASK_LAST_COMMAND = 8,  ///< engine -> device: answer with LAST_COMMAND (sent after every attach)
  HOLD = 9,              ///< engine -> device: hold all motion, keeping the command (a controller is lost)
  CONTINUE = 10,         ///< engine -> device: go on with the command held (the hold is acknowledged)
};

/// The payload layout version of every type above; a change to any wire struct below bumps it.
/// 2: a sample carries its name; a command carries its place, command name and parameters, a device signal its
/// name (hot reload, issue 7). 3: both of these together. 4: command ids are 64 bits (the engine's command seq,
/// one id end to end); a status carries the device's message; stop and ask-last-command are types of their own;
/// a signal and a sample lost their unused ids (issue 12). 5: hold and continue (issue 15).
inline constexpr std::uint16_t message_layout_version = 5;

/// Longest program or position file name a command carries.
inline constexpr std::size_t max_command_path = 2000;
/// Longest place id or command name a command carries, and longest signal name.
inline constexpr std::size_t max_command_name = 255;
/// Most values one sample carries.
inline constexpr std::size_t max_sample_values = 64;
/// Longest name of a sample.
inline constexpr std::size_t max_sample_name = 128;
/// Longest message a status carries; a longer one is cut (status_message_prefix()).
inline constexpr std::size_t max_status_message = 255;

/// How a command ended, or that it progresses.
enum class StatusKind : std::uint8_t { DONE = 1, FAILED = 2, PROGRESS = 3 };
/// What a signal's value means.
enum class SignalKind : std::uint8_t { BOOLEAN = 1, NUMBER = 2 };

/// Run a subtask: everything the device needs, by name, so a device never looks into the net (which a hot
/// reload may replace). The text fields are views into the frame (or the caller's strings when encoding).
struct Command {
  std::uint64_t command_id = 0;  ///< the engine's command seq: the plugin's `seq`, the status's id, the journal's
  std::string_view place;     ///< the action place's id
  std::string_view command;   ///< the subtask: MOVE, GRASP, wait, ...
  std::string_view program;   ///< sequence-program file, "" when none
  std::string_view position;  ///< position-data file, "" when none
  std::string_view params;    ///< the action's parameters as key NUL value NUL pairs (encode_params)
};

/// The parameters of a command in their wire form: key NUL value NUL per pair.
std::string encode_params(const std::map<std::string, std::string>& params);

/// Takes the first key/value pair off `params` (the wire form); false when none is left.
/// @note Any thread; noexcept, allocation-free.
bool next_param(std::string_view& params, std::string_view& key, std::string_view& value) noexcept;

/// The end status (or progress) of one command.
struct Status {
  std::uint64_t command_id = 0;
  StatusKind kind = StatusKind::DONE;
  float progress = 0.0F;     ///< 0..1 when PROGRESS
  std::string_view message;  ///< what the device said (why it failed); encoded cut to max_status_message, no NUL
};

/// The part of a device's message a status carries: up to its first NUL and at most max_status_message bytes,
/// never ending inside a UTF-8 sequence.
/// @note Any thread; noexcept, allocation-free.
std::string_view status_message_prefix(std::string_view message) noexcept;

/// A gate signal's new value, from a device, which names its signals locally (`parts_present`).
struct Signal {
  SignalKind kind = SignalKind::BOOLEAN;
  double value = 0.0;      ///< 0 or 1 for BOOLEAN
  std::string_view name;   ///< device -> engine: the device's own name of the signal (a view, like Command's)
};

/// Named values at one instant (views into the frame, or into the caller's memory when encoding).
struct Sample {
  std::uint64_t time_ns = 0;    ///< monotonic_ns() when the device took it
  std::span<const double> values;
  std::string_view name;  ///< the device's local name, e.g. `summary.parts_delivered`; no NUL
};

/// What a device knows of its last command, the answer to the engine's question after an attach.
struct LastCommand {
  std::uint64_t seq = 0;             ///< its command id, 0 when the device never received one
  std::uint8_t state = 0;            ///< cellnet_command_state: 0 none, 1 running, 2 done, 3 failed
  bool first_attach = true;          ///< this device process never served another supervisor: it knows nothing older
};

/// Stop all motion now; no fields.
struct Stop {};

/// Say what became of your last command (answered with LastCommand); no fields.
struct AskLastCommand {};

/// Hold all motion where it is and keep the command under way: it neither fails nor moves on until Continue.
/// No fields.
struct Hold {};

/// Go on with the command a Hold held; no fields.
struct Continue {};

/// Any message; monostate is no message (what a refused frame decodes to; it cannot be encoded).
using Message =
    std::variant<std::monostate, Command, Status, Signal, Sample, LastCommand, Stop, AskLastCommand, Hold, Continue>;

/// Why a frame was refused.
enum class DecodeError : std::uint8_t {
  NONE = 0,
  UNKNOWN_TYPE,   ///< the type is not a MessageType
  WRONG_VERSION,  ///< the payload layout version is not ours
  WRONG_SIZE,     ///< the size does not match what the type's fields say
  BAD_FIELD,      ///< a field holds a value outside its range (a status kind, a NaN progress, ...)
};

/// Number of DecodeError values, for counters.
inline constexpr std::size_t decode_error_count = 5;

/// The text of a DecodeError, for logs and traces.
std::string_view to_string(DecodeError error) noexcept;

/// A message decoded from a frame, or why it was refused.
struct DecodeResult {
  DecodeError error = DecodeError::NONE;
  Message message;
  /// True when the frame was accepted.
  [[nodiscard]] bool ok() const noexcept { return error == DecodeError::NONE; }
};

/// Checks a frame's type, version and size against its fields and decodes it; never reads outside payload.
/// Views in the result (a command's paths, a sample's values) point into payload.
/// @note Any thread; pure, noexcept, allocation-free; real-time safe.
DecodeResult decode(const FrameHeader& header, std::span<const std::byte> payload) noexcept;

/// Bytes an encoded message takes, with its type; size 0 and type 0 when the message cannot be encoded
/// (a path or value count too large).
struct EncodedMessage {
  std::uint16_t type = 0;
  std::size_t size = 0;
};

/// Encodes a message into out (at least max_message_payload bytes).
/// @note Any thread; noexcept, allocation-free.
EncodedMessage encode(const Message& message, std::span<std::byte, max_message_payload> out) noexcept;

/// Decodes frames and counts the ones it refuses, by reason (receive() also counts them in the ring, where
/// every process sees them).
class MessageDecoder {
 public:
  /// Decodes one frame, counting it if refused.
  /// @note The consumer thread that owns this decoder; noexcept.
  DecodeResult decode(const ReceivedFrame& frame) noexcept;
  /// Frames refused so far.
  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }
  /// Frames refused for one reason.
  [[nodiscard]] std::uint64_t refused(DecodeError reason) const noexcept {
    return refused_by_reason_[static_cast<std::size_t>(reason)];
  }
  /// Frames accepted so far.
  [[nodiscard]] std::uint64_t accepted() const noexcept { return accepted_; }

 private:
  std::uint64_t accepted_ = 0;
  std::uint64_t refused_ = 0;
  std::array<std::uint64_t, decode_error_count> refused_by_reason_{};
};

/// What receive() did.
enum class ReceiveStatus {
  OK,     ///< a message was received
  EMPTY,  ///< no good message is waiting (malformed and refused frames before it were skipped and counted)
};

/// Encodes a message and pushes it; FULL is back-pressure, TOO_LARGE a message that cannot be encoded.
/// @note Producer thread of the ring only; lock-free; real-time safe.
template <std::size_t Capacity>
PushStatus send(SpscRing<Capacity>& ring, const Message& message) noexcept {
  std::array<std::byte, max_message_payload> buffer;  // NOLINT: filled by encode before use
  const EncodedMessage encoded = encode(message, buffer);
  if (encoded.type == 0) {
    return PushStatus::TOO_LARGE;
  }
  return ring.try_push(encoded.type, message_layout_version, std::span(buffer.data(), encoded.size));
}

/// Pops frames into frame until one decodes, into message (whose views point into frame). A malformed frame
/// (ring.malformed_count()) or a refused one (ring.refused_count()) is counted and skipped, so that one bad frame
/// does not hide the good ones behind it.
/// @note Consumer thread of the ring only; lock-free; real-time safe (bounded by what the ring holds).
template <std::size_t Capacity>
ReceiveStatus receive(SpscRing<Capacity>& ring, ReceivedFrame& frame, MessageDecoder& decoder,
                      Message& message) noexcept {
  for (;;) {
    switch (ring.try_pop(frame)) {
      case PopStatus::EMPTY:
        return ReceiveStatus::EMPTY;
      case PopStatus::MALFORMED:
        continue;  // the ring counted it
      case PopStatus::OK:
        break;
    }
    DecodeResult decoded = decoder.decode(frame);
    if (decoded.ok()) {
      message = decoded.message;
      return ReceiveStatus::OK;
    }
    ring.count_refused();
  }
}

}  // namespace cellnet::ipc
