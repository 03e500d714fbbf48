// SPDX-License-Identifier: Apache-2.0
// libFuzzer target over the message decoder and the ring's consumer side: arbitrary bytes as a frame must be
// accepted or refused (and counted), never crash, never read outside the frame.
//
// Input: 2 bytes type, 2 bytes version, then the payload (its size is the rest of the input, capped at the
// maximum; one bit of the first byte picks an over-long size to exercise the size check).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "cellnet/ipc/message.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cellnet::ipc;
  if (size < 4) {
    return 0;
  }
  static auto frame = std::make_unique<ReceivedFrame>();
  static auto ring = std::make_unique<SpscRing<256>>();
  static MessageDecoder decoder;

  std::memcpy(&frame->header.type, data, 2);
  std::memcpy(&frame->header.version, data + 2, 2);
  const std::size_t payload_size = std::min(size - 4, max_message_payload);
  std::memcpy(frame->payload, data + 4, payload_size);
  frame->header.size = static_cast<std::uint32_t>(payload_size);
  if ((data[0] & 0x80U) != 0) {
    frame->header.size = static_cast<std::uint32_t>(max_message_payload + 1 + data[1]);  // impossible size
  }
  const DecodeResult result = decoder.decode(*frame);
  if (result.ok()) {
    // Whatever decodes must encode again and survive a trip through a ring.
    if (send(*ring, result.message) == PushStatus::OK) {
      auto received = std::make_unique<ReceivedFrame>();
      Message message;
      if (receive(*ring, *received, decoder, message) != ReceiveStatus::OK) {
        __builtin_trap();
      }
    }
  }
  // The raw decode entry point with a payload that does not match the header must refuse.
  const FrameHeader lying{frame->header.type, frame->header.version,
                          static_cast<std::uint32_t>(payload_size + 1)};
  if (decode(lying, std::span<const std::byte>(frame->payload, payload_size)).ok()) {
    __builtin_trap();
  }
  return 0;
}
