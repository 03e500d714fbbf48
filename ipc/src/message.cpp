// SPDX-License-Identifier: Apache-2.0
#include "cellnet/ipc/message.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <iterator>

namespace cellnet::ipc {
namespace {

// The wire structs: fixed layout, little-endian like every machine this runs on, checked below.
// Followed by the place, command, program, position and params texts, in this order.
struct CommandWire {
  std::uint64_t command_id;
  std::uint16_t place_size;
  std::uint16_t command_size;
  std::uint16_t program_size;
  std::uint16_t position_size;
  std::uint16_t params_size;
  std::uint16_t reserved[3];
};
// Followed by `message_size` bytes of message.
struct StatusWire {
  std::uint64_t command_id;
  std::uint8_t kind;
  std::uint8_t reserved;
  std::uint16_t message_size;
  float progress;
};
// Followed by `name_size` bytes of name.
struct SignalWire {
  std::uint8_t kind;
  std::uint8_t name_size;
  std::uint8_t reserved[6];
  double value;
};
// Followed by `count` doubles, then `name_size` bytes of name (after the values, which stay 8-byte aligned).
struct SampleWire {
  std::uint16_t count;
  std::uint16_t name_size;
  std::uint32_t reserved;
  std::uint64_t time_ns;
};
struct LastCommandWire {
  std::uint64_t seq;
  std::uint8_t state;
  std::uint8_t first_attach;
  std::uint8_t reserved[6];
};
static_assert(sizeof(LastCommandWire) == 16);
static_assert(sizeof(CommandWire) == 24 && sizeof(StatusWire) == 16 && sizeof(SignalWire) == 16);
static_assert(sizeof(SampleWire) == 16);
static_assert(offsetof(CommandWire, command_id) == 0 && offsetof(StatusWire, command_id) == 0,
              "a command id is 64 bits at the start of both");
static_assert(sizeof(CommandWire) + 2 * max_command_path <= max_message_payload);
static_assert(sizeof(StatusWire) + max_status_message <= max_message_payload);
static_assert(max_status_message <= UINT16_MAX, "a status's message size is two bytes on the wire");
static_assert(max_command_name <= UINT8_MAX, "a signal's name size is one byte on the wire");

bool has_nul(std::string_view text) noexcept { return text.find('\0') != std::string_view::npos; }

/// The wire form of parameters is key NUL value NUL ...: empty, or ending in NUL with an even count.
bool params_well_formed(std::string_view params) noexcept {
  if (params.empty()) return true;
  if (params.back() != '\0') return false;
  std::size_t nuls = 0;
  for (char c : params) nuls += c == '\0' ? 1U : 0U;
  return nuls % 2 == 0;
}
static_assert(sizeof(SampleWire) + max_sample_values * sizeof(double) + max_sample_name <= max_message_payload);

template <class Wire>
Wire load(std::span<const std::byte> payload) noexcept {
  Wire wire;
  std::memcpy(&wire, payload.data(), sizeof wire);
  return wire;
}

template <class Wire>
std::size_t store(const Wire& wire, std::span<std::byte> out) noexcept {
  std::memcpy(out.data(), &wire, sizeof wire);
  return sizeof wire;
}

DecodeResult refuse(DecodeError error) noexcept {
  return DecodeResult{error, std::monostate{}};
}

/// The text that follows a wire struct.
std::string_view text_after(std::span<const std::byte> payload, std::size_t offset, std::size_t size) noexcept {
  return {reinterpret_cast<const char*>(payload.data() + offset), size};
}

/// Copies text into out at size (nothing for an empty view, whose data() may be null); the new size.
std::size_t append(std::span<std::byte> out, std::size_t size, std::string_view text) noexcept {
  if (!text.empty()) std::memcpy(out.data() + size, text.data(), text.size());
  return size + text.size();
}

DecodeResult decode_command(std::span<const std::byte> payload) noexcept {
  if (payload.size() < sizeof(CommandWire)) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const auto wire = load<CommandWire>(payload);
  if (wire.place_size > max_command_name || wire.command_size > max_command_name ||
      wire.program_size > max_command_path || wire.position_size > max_command_path || wire.reserved[0] != 0 ||
      wire.reserved[1] != 0 || wire.reserved[2] != 0) {
    return refuse(DecodeError::BAD_FIELD);
  }
  const std::size_t text_size = std::size_t{wire.place_size} + wire.command_size + wire.program_size +
                                wire.position_size + wire.params_size;
  if (payload.size() != sizeof(CommandWire) + text_size) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  std::size_t offset = sizeof(CommandWire);
  auto take = [&payload, &offset](std::size_t size) {
    const std::string_view view = text_after(payload, offset, size);
    offset += size;
    return view;
  };
  Command command;
  command.command_id = wire.command_id;
  command.place = take(wire.place_size);
  command.command = take(wire.command_size);
  command.program = take(wire.program_size);
  command.position = take(wire.position_size);
  command.params = take(wire.params_size);
  if (has_nul(command.place) || has_nul(command.command) || has_nul(command.program) || has_nul(command.position) ||
      !params_well_formed(command.params)) {
    return refuse(DecodeError::BAD_FIELD);
  }
  return DecodeResult{DecodeError::NONE, command};
}

DecodeResult decode_status(std::span<const std::byte> payload) noexcept {
  if (payload.size() < sizeof(StatusWire)) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const auto wire = load<StatusWire>(payload);
  if (payload.size() != sizeof(StatusWire) + wire.message_size) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const std::string_view message = text_after(payload, sizeof(StatusWire), wire.message_size);
  if (wire.kind < static_cast<std::uint8_t>(StatusKind::DONE) ||
      wire.kind > static_cast<std::uint8_t>(StatusKind::PROGRESS) || !std::isfinite(wire.progress) ||
      wire.progress < 0.0F || wire.progress > 1.0F || wire.reserved != 0 || wire.message_size > max_status_message ||
      has_nul(message)) {
    return refuse(DecodeError::BAD_FIELD);
  }
  return DecodeResult{DecodeError::NONE,
                      Status{wire.command_id, static_cast<StatusKind>(wire.kind), wire.progress, message}};
}

DecodeResult decode_signal(std::span<const std::byte> payload) noexcept {
  if (payload.size() < sizeof(SignalWire)) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const auto wire = load<SignalWire>(payload);
  if (payload.size() != sizeof(SignalWire) + wire.name_size) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const bool boolean_ok =
      wire.kind == static_cast<std::uint8_t>(SignalKind::BOOLEAN) && (wire.value == 0.0 || wire.value == 1.0);
  const bool number_ok =
      wire.kind == static_cast<std::uint8_t>(SignalKind::NUMBER) && std::isfinite(wire.value);
  const std::string_view name = text_after(payload, sizeof(SignalWire), wire.name_size);
  const bool reserved_zero = std::all_of(std::begin(wire.reserved), std::end(wire.reserved),
                                         [](std::uint8_t b) { return b == 0; });
  if ((!boolean_ok && !number_ok) || !reserved_zero || has_nul(name)) {
    return refuse(DecodeError::BAD_FIELD);
  }
  return DecodeResult{DecodeError::NONE, Signal{static_cast<SignalKind>(wire.kind), wire.value, name}};
}

DecodeResult decode_sample(std::span<const std::byte> payload) noexcept {
  if (payload.size() < sizeof(SampleWire)) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const auto wire = load<SampleWire>(payload);
  if (wire.count > max_sample_values || wire.name_size > max_sample_name || wire.reserved != 0) {
    return refuse(DecodeError::BAD_FIELD);
  }
  const std::size_t values_size = wire.count * sizeof(double);
  if (payload.size() != sizeof(SampleWire) + values_size + wire.name_size) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const std::string_view name = text_after(payload, sizeof(SampleWire) + values_size, wire.name_size);
  if (has_nul(name)) {
    return refuse(DecodeError::BAD_FIELD);
  }
  // Ring payloads start 8-byte aligned (slot + 8-byte header + 16-byte wire), so the values may be viewed in
  // place.
  const std::byte* values = payload.data() + sizeof(SampleWire);
  if (reinterpret_cast<std::uintptr_t>(values) % alignof(double) != 0) {
    return refuse(DecodeError::BAD_FIELD);
  }
  return DecodeResult{DecodeError::NONE,
                      Sample{wire.time_ns,
                             std::span<const double>(reinterpret_cast<const double*>(values), wire.count), name}};
}

/// A message with no fields: its payload is empty.
template <class Empty>
DecodeResult decode_empty(std::span<const std::byte> payload) noexcept {
  return payload.empty() ? DecodeResult{DecodeError::NONE, Empty{}} : refuse(DecodeError::WRONG_SIZE);
}

DecodeResult decode_last_command(std::span<const std::byte> payload) noexcept {
  if (payload.size() != sizeof(LastCommandWire)) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  const auto wire = load<LastCommandWire>(payload);
  if (wire.state > 3 || wire.first_attach > 1) {
    return refuse(DecodeError::BAD_FIELD);
  }
  return DecodeResult{DecodeError::NONE, LastCommand{wire.seq, wire.state, wire.first_attach == 1}};
}

bool known_type(std::uint16_t type) noexcept {
  switch (static_cast<MessageType>(type)) {
    case MessageType::COMMAND:
    case MessageType::STATUS:
    case MessageType::SIGNAL:
    case MessageType::SAMPLE:
    case MessageType::LAST_COMMAND:
    case MessageType::STOP:
    case MessageType::ASK_LAST_COMMAND:
    case MessageType::HOLD:
    case MessageType::CONTINUE:
      return true;
  }
  return false;
}

}  // namespace

std::string_view status_message_prefix(std::string_view message) noexcept {
  message = message.substr(0, message.find('\0'));
  if (message.size() <= max_status_message) return message;
  std::size_t size = max_status_message;
  // Cut before the sequence the limit falls into: back over its continuation bytes (10xxxxxx) to its lead byte.
  while (size > 0 && (static_cast<unsigned char>(message[size]) & 0xC0U) == 0x80U) --size;
  return message.substr(0, size);
}

std::string encode_params(const std::map<std::string, std::string>& params) {
  std::string out;
  for (const auto& [key, value] : params) {
    out.append(key).push_back('\0');
    out.append(value).push_back('\0');
  }
  return out;
}

bool next_param(std::string_view& params, std::string_view& key, std::string_view& value) noexcept {
  const std::size_t key_end = params.find('\0');
  if (key_end == std::string_view::npos) return false;
  const std::size_t value_end = params.find('\0', key_end + 1);
  if (value_end == std::string_view::npos) return false;
  key = params.substr(0, key_end);
  value = params.substr(key_end + 1, value_end - key_end - 1);
  params.remove_prefix(value_end + 1);
  return true;
}

std::string_view to_string(DecodeError error) noexcept {
  switch (error) {
    case DecodeError::NONE:
      return "none";
    case DecodeError::UNKNOWN_TYPE:
      return "unknown message type";
    case DecodeError::WRONG_VERSION:
      return "wrong message layout version";
    case DecodeError::WRONG_SIZE:
      return "size does not match the message's fields";
    case DecodeError::BAD_FIELD:
      return "a field is out of range";
  }
  return "unknown decode error";
}

DecodeResult decode(const FrameHeader& header, std::span<const std::byte> payload) noexcept {
  if (payload.size() != header.size || payload.size() > max_message_payload) {
    return refuse(DecodeError::WRONG_SIZE);
  }
  if (!known_type(header.type)) {
    return refuse(DecodeError::UNKNOWN_TYPE);
  }
  if (header.version != message_layout_version) {
    return refuse(DecodeError::WRONG_VERSION);
  }
  switch (static_cast<MessageType>(header.type)) {
    case MessageType::COMMAND:
      return decode_command(payload);
    case MessageType::STATUS:
      return decode_status(payload);
    case MessageType::SIGNAL:
      return decode_signal(payload);
    case MessageType::SAMPLE:
      return decode_sample(payload);
    case MessageType::LAST_COMMAND:
      return decode_last_command(payload);
    case MessageType::STOP:
      return decode_empty<Stop>(payload);
    case MessageType::ASK_LAST_COMMAND:
      return decode_empty<AskLastCommand>(payload);
    case MessageType::HOLD:
      return decode_empty<Hold>(payload);
    case MessageType::CONTINUE:
      return decode_empty<Continue>(payload);
  }
  return refuse(DecodeError::UNKNOWN_TYPE);
}

EncodedMessage encode(const Message& message, std::span<std::byte, max_message_payload> out) noexcept {
  struct Encoder {
    std::span<std::byte> out;
    EncodedMessage operator()(const Command& command) const noexcept {
      const std::size_t text_size = command.place.size() + command.command.size() + command.program.size() +
                                    command.position.size() + command.params.size();
      if (command.place.size() > max_command_name || command.command.size() > max_command_name ||
          command.program.size() > max_command_path || command.position.size() > max_command_path ||
          sizeof(CommandWire) + text_size > out.size()) {
        return {};
      }
      const CommandWire wire{command.command_id,
                             static_cast<std::uint16_t>(command.place.size()),
                             static_cast<std::uint16_t>(command.command.size()),
                             static_cast<std::uint16_t>(command.program.size()),
                             static_cast<std::uint16_t>(command.position.size()),
                             static_cast<std::uint16_t>(command.params.size()),
                             {}};
      std::size_t size = store(wire, out);
      for (std::string_view field : {command.place, command.command, command.program, command.position, command.params}) {
        size = append(out, size, field);
      }
      return {static_cast<std::uint16_t>(MessageType::COMMAND), size};
    }
    EncodedMessage operator()(const Status& status) const noexcept {
      const std::string_view message = status_message_prefix(status.message);
      const StatusWire wire{status.command_id, static_cast<std::uint8_t>(status.kind), 0,
                            static_cast<std::uint16_t>(message.size()), status.progress};
      return {static_cast<std::uint16_t>(MessageType::STATUS), append(out, store(wire, out), message)};
    }
    EncodedMessage operator()(const Signal& signal) const noexcept {
      if (signal.name.size() > max_command_name) {
        return {};
      }
      const SignalWire wire{static_cast<std::uint8_t>(signal.kind), static_cast<std::uint8_t>(signal.name.size()), {},
                            signal.value};
      return {static_cast<std::uint16_t>(MessageType::SIGNAL), append(out, store(wire, out), signal.name)};
    }
    EncodedMessage operator()(const Sample& sample) const noexcept {
      if (sample.values.size() > max_sample_values || sample.name.size() > max_sample_name) {
        return {};
      }
      const SampleWire wire{static_cast<std::uint16_t>(sample.values.size()),
                            static_cast<std::uint16_t>(sample.name.size()), 0, sample.time_ns};
      std::size_t size = store(wire, out);
      if (!sample.values.empty()) std::memcpy(out.data() + size, sample.values.data(), sample.values.size_bytes());
      size += sample.values.size_bytes();
      return {static_cast<std::uint16_t>(MessageType::SAMPLE), append(out, size, sample.name)};
    }
    EncodedMessage operator()(const Stop&) const noexcept { return {static_cast<std::uint16_t>(MessageType::STOP), 0}; }
    EncodedMessage operator()(const AskLastCommand&) const noexcept {
      return {static_cast<std::uint16_t>(MessageType::ASK_LAST_COMMAND), 0};
    }
    EncodedMessage operator()(const Hold&) const noexcept { return {static_cast<std::uint16_t>(MessageType::HOLD), 0}; }
    EncodedMessage operator()(const Continue&) const noexcept {
      return {static_cast<std::uint16_t>(MessageType::CONTINUE), 0};
    }
    EncodedMessage operator()(std::monostate) const noexcept { return {}; }
    EncodedMessage operator()(const LastCommand& last) const noexcept {
      const LastCommandWire wire{last.seq, last.state, static_cast<std::uint8_t>(last.first_attach ? 1 : 0), {}};
      return {static_cast<std::uint16_t>(MessageType::LAST_COMMAND), store(wire, out)};
    }
  };
  return std::visit(Encoder{out}, message);
}

DecodeResult MessageDecoder::decode(const ReceivedFrame& frame) noexcept {
  DecodeResult result = frame.header.size > max_message_payload ? refuse(DecodeError::WRONG_SIZE)
                                                                : ipc::decode(frame.header, frame.bytes());
  if (result.ok()) {
    ++accepted_;
  } else {
    ++refused_;
    ++refused_by_reason_[static_cast<std::size_t>(result.error)];
  }
  return result;
}

}  // namespace cellnet::ipc
