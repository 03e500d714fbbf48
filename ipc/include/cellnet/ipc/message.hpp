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
  HEARTBEAT = 5,  ///< either way: I am alive
  LAST_COMMAND = 6,  ///< device -> engine: what the device knows of its last command (asked after an attach)
};

/// The payload layout version of every type above; a change to any wire struct below bumps it.
/// 2: a sample carries its name; a command carries its place, command name and parameters, a device signal its
/// name (hot reload, issue 7). 3: both of these together.
inline constexpr std::uint16_t message_layout_version = 3;

/// Longest program or position file name a command carries.
inline constexpr std::size_t max_command_path = 2000;
/// Longest place id or command name a command carries, and longest signal name.
inline constexpr std::size_t max_command_name = 255;
/// Most values one sample carries.
inline constexpr std::size_t max_sample_values = 64;
/// Longest name of a sample.
inline constexpr std::size_t max_sample_name = 128;

/// How a command ended, or that it progresses.
enum class StatusKind : std::uint8_t { DONE = 1, FAILED = 2, PROGRESS = 3 };
/// What a signal's value means.
enum class SignalKind : std::uint8_t { BOOLEAN = 1, NUMBER = 2 };

/// Run a subtask: everything the device needs, by name, so a device never looks into the net (which a hot
/// reload may replace). The text fields are views into the frame (or the caller's strings when encoding).
struct Command {
  std::uint32_t command_id = 0;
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
  std::uint32_t command_id = 0;
  StatusKind kind = StatusKind::DONE;
  std::int32_t code = 0;  ///< device-specific reason when FAILED
  float progress = 0.0F;  ///< 0..1 when PROGRESS
};

/// A gate signal's new value. A device names its signals locally (`parts_present`); the engine sends the
/// reserved ids of the host (stop) with no name.
struct Signal {
  std::uint32_t signal_id = 0;
  SignalKind kind = SignalKind::BOOLEAN;
  double value = 0.0;      ///< 0 or 1 for BOOLEAN
  std::string_view name;   ///< device -> engine: the device's own name of the signal (a view, like Command's)
};

/// Named values at one instant (views into the frame, or into the caller's memory when encoding).
struct Sample {
  std::uint32_t sensor_id = 0;  ///< free for the device's own numbering; the engine goes by name
  std::uint64_t time_ns = 0;    ///< monotonic_ns() when the device took it
  std::span<const double> values;
  std::string_view name;  ///< the device's local name, e.g. `summary.parts_delivered`; no NUL
};

/// A liveness beat.
struct Heartbeat {
  std::uint64_t time_ns = 0;
  std::int32_t pid = 0;
  std::uint32_t endpoint = 0;
};

/// What a device knows of its last command, the answer to the engine's question after an attach.
struct LastCommand {
  std::uint64_t seq = 0;             ///< its command id, 0 when the device never received one
  std::uint8_t state = 0;            ///< cellnet_command_state: 0 none, 1 running, 2 done, 3 failed
  bool first_attach = true;          ///< this device process never served another supervisor: it knows nothing older
};

/// Any message.
using Message = std::variant<Command, Status, Signal, Sample, Heartbeat, LastCommand>;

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

/// Decodes frames and counts the ones it refuses, by reason.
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
enum class ReceiveStatus { OK, EMPTY, MALFORMED };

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

/// Pops one frame into frame and decodes it into message (whose views point into frame).
/// @note Consumer thread of the ring only; lock-free; real-time safe.
template <std::size_t Capacity>
ReceiveStatus receive(SpscRing<Capacity>& ring, ReceivedFrame& frame, MessageDecoder& decoder,
                      Message& message) noexcept {
  switch (ring.try_pop(frame)) {
    case PopStatus::EMPTY:
      return ReceiveStatus::EMPTY;
    case PopStatus::MALFORMED:
      return ReceiveStatus::MALFORMED;
    case PopStatus::OK:
      break;
  }
  DecodeResult decoded = decoder.decode(frame);
  if (!decoded.ok()) {
    return ReceiveStatus::MALFORMED;
  }
  message = decoded.message;
  return ReceiveStatus::OK;
}

}  // namespace cellnet::ipc
