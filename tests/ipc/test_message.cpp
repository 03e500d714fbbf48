// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <iterator>
#include <memory>
#include <random>

#include "cellnet/ipc/message.hpp"

namespace cellnet::ipc {
namespace {

/// Sends one message through a ring and decodes it again.
class MessageRoundTrip : public ::testing::Test {
 protected:
  DecodeResult round_trip(const Message& message) {
    EXPECT_EQ(send(*ring_, message), PushStatus::OK);
    EXPECT_EQ(ring_->try_pop(*frame_), PopStatus::OK);
    return sut_.decode(*frame_);
  }
  std::unique_ptr<SpscRing<256>> ring_ = std::make_unique<SpscRing<256>>();
  std::unique_ptr<ReceivedFrame> frame_ = std::make_unique<ReceivedFrame>();
  MessageDecoder sut_;
};

TEST_F(MessageRoundTrip, CommandKeepsItsPlaceNameFilesAndParameters) {
  const std::string params = encode_params({{"interval", "0.5"}, {"speed", ""}});
  const auto result =
      round_trip(Command{7, "to_station/grasp", "GRASP", "programs/pick.val", "positions/station_a.pos", params});
  ASSERT_TRUE(result.ok()) << to_string(result.error);
  const auto& command = std::get<Command>(result.message);
  EXPECT_EQ(command.command_id, 7U);
  EXPECT_EQ(command.place, "to_station/grasp");
  EXPECT_EQ(command.command, "GRASP");
  EXPECT_EQ(command.program, "programs/pick.val");
  EXPECT_EQ(command.position, "positions/station_a.pos");
  std::string_view rest = command.params;
  std::string_view key;
  std::string_view value;
  ASSERT_TRUE(next_param(rest, key, value));
  EXPECT_EQ(key, "interval");
  EXPECT_EQ(value, "0.5");
  ASSERT_TRUE(next_param(rest, key, value));
  EXPECT_EQ(key, "speed");
  EXPECT_EQ(value, "");
  EXPECT_FALSE(next_param(rest, key, value));
  EXPECT_GT(frame_->header.size, first_slot_payload);  // it really spans slots
}

TEST_F(MessageRoundTrip, DeviceSignalKeepsItsName) {
  const auto result = round_trip(Signal{SignalKind::NUMBER, 1.0, "parts_present"});
  ASSERT_TRUE(result.ok()) << to_string(result.error);
  EXPECT_EQ(std::get<Signal>(result.message).name, "parts_present");
}

TEST_F(MessageRoundTrip, StatusSignalSampleAndLastCommandKeepTheirFields) {
  auto status = round_trip(Status{9, StatusKind::PROGRESS, 0.5F, {}});
  ASSERT_TRUE(status.ok());
  EXPECT_EQ(std::get<Status>(status.message).kind, StatusKind::PROGRESS);
  EXPECT_FLOAT_EQ(std::get<Status>(status.message).progress, 0.5F);

  auto signal = round_trip(Signal{SignalKind::NUMBER, -2.25, {}});
  ASSERT_TRUE(signal.ok());
  EXPECT_DOUBLE_EQ(std::get<Signal>(signal.message).value, -2.25);

  const double values[] = {1.0, 2.0, 3.5};
  auto sample = round_trip(Sample{123456, values, "summary.parts_delivered"});
  ASSERT_TRUE(sample.ok());
  ASSERT_EQ(std::get<Sample>(sample.message).values.size(), 3U);
  EXPECT_DOUBLE_EQ(std::get<Sample>(sample.message).values[2], 3.5);
  EXPECT_EQ(std::get<Sample>(sample.message).name, "summary.parts_delivered");
  EXPECT_EQ(std::get<Sample>(sample.message).time_ns, 123456U);

  auto last = round_trip(LastCommand{7, 2, false});
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(std::get<LastCommand>(last.message).seq, 7U);
  EXPECT_EQ(std::get<LastCommand>(last.message).state, 2U);
  EXPECT_FALSE(std::get<LastCommand>(last.message).first_attach);
  EXPECT_EQ(sut_.accepted(), 4U);
  EXPECT_EQ(sut_.refused(), 0U);
}

TEST_F(MessageRoundTrip, CommandIdAboveTwoToThe32KeepsEveryBitInCommandAndStatus) {
  constexpr std::uint64_t id = (std::uint64_t{1} << 32) + 5;  // a u32 would make it 5
  const auto command = round_trip(Command{id, "p", "MOVE", "", "", ""});
  ASSERT_TRUE(command.ok()) << to_string(command.error);
  EXPECT_EQ(std::get<Command>(command.message).command_id, id);
  const auto status = round_trip(Status{id, StatusKind::DONE, 0.0F, {}});
  ASSERT_TRUE(status.ok()) << to_string(status.error);
  EXPECT_EQ(std::get<Status>(status.message).command_id, id);
}

TEST_F(MessageRoundTrip, FailedStatusKeepsTheDevicesMessage) {
  const auto result = round_trip(Status{3, StatusKind::FAILED, 0.0F, "gripper jammed: no part in the jaws"});
  ASSERT_TRUE(result.ok()) << to_string(result.error);
  EXPECT_EQ(std::get<Status>(result.message).kind, StatusKind::FAILED);
  EXPECT_EQ(std::get<Status>(result.message).message, "gripper jammed: no part in the jaws");
}

TEST_F(MessageRoundTrip, OverLongStatusMessageIsCutAtTheLimitWithoutSplittingACharacter) {
  // The limit falls between the two bytes of the "é": the whole character goes.
  const std::string message = std::string(max_status_message - 1, 'a') + "\xC3\xA9" + std::string(300, 'b');
  const auto result = round_trip(Status{3, StatusKind::FAILED, 0.0F, message});
  ASSERT_TRUE(result.ok()) << to_string(result.error);
  EXPECT_EQ(std::get<Status>(result.message).message, std::string(max_status_message - 1, 'a'));
  EXPECT_LE(frame_->header.size, 16 + max_status_message);
}

TEST(StatusMessagePrefix, MessageEndsAtItsFirstNulAndWithinTheLimit) {
  EXPECT_EQ(status_message_prefix(std::string_view("stuck\0garbage", 13)), "stuck");
  EXPECT_EQ(status_message_prefix(std::string(1000, 'x')).size(), max_status_message);
  EXPECT_EQ(status_message_prefix(""), "");
}

TEST_F(MessageRoundTrip, StopAndAskLastCommandDecodeAsTheirOwnTypes) {
  const auto stop = round_trip(Stop{});
  ASSERT_TRUE(stop.ok()) << to_string(stop.error);
  EXPECT_EQ(frame_->header.type, static_cast<std::uint16_t>(MessageType::STOP));
  EXPECT_TRUE(std::holds_alternative<Stop>(stop.message));
  const auto ask = round_trip(AskLastCommand{});
  ASSERT_TRUE(ask.ok()) << to_string(ask.error);
  EXPECT_EQ(frame_->header.type, static_cast<std::uint16_t>(MessageType::ASK_LAST_COMMAND));
  EXPECT_TRUE(std::holds_alternative<AskLastCommand>(ask.message));
}

TEST_F(MessageRoundTrip, HoldAndContinueDecodeAsTheirOwnTypes) {
  const auto hold = round_trip(Hold{});
  ASSERT_TRUE(hold.ok()) << to_string(hold.error);
  EXPECT_EQ(frame_->header.type, static_cast<std::uint16_t>(MessageType::HOLD));
  EXPECT_TRUE(std::holds_alternative<Hold>(hold.message));
  const auto go_on = round_trip(Continue{});
  ASSERT_TRUE(go_on.ok()) << to_string(go_on.error);
  EXPECT_EQ(frame_->header.type, static_cast<std::uint16_t>(MessageType::CONTINUE));
  EXPECT_TRUE(std::holds_alternative<Continue>(go_on.message));
}

TEST(MessageEncode, NoMessageCannotBeSent) {
  auto ring = std::make_unique<SpscRing<256>>();
  EXPECT_EQ(send(*ring, Message{}), PushStatus::TOO_LARGE);
}

TEST(MessageReceive, RefusedFrameIsCountedAndTheNextGoodFrameIsStillReceived) {
  auto sut = std::make_unique<SpscRing<256>>();
  auto frame = std::make_unique<ReceivedFrame>();
  MessageDecoder decoder;
  const std::byte nothing[1] = {};
  // A frame of another build's message layout, then a good one.
  ASSERT_EQ(sut->try_push(static_cast<std::uint16_t>(MessageType::STOP), message_layout_version + 1,
                          std::span(nothing, 0)),
            PushStatus::OK);
  ASSERT_EQ(send(*sut, Status{11, StatusKind::DONE, 0.0F, {}}), PushStatus::OK);
  Message message;
  ASSERT_EQ(receive(*sut, *frame, decoder, message), ReceiveStatus::OK);
  ASSERT_TRUE(std::holds_alternative<Status>(message));
  EXPECT_EQ(std::get<Status>(message).command_id, 11U);
  EXPECT_EQ(sut->refused_count(), 1U);
  EXPECT_EQ(decoder.refused(DecodeError::WRONG_VERSION), 1U);
  EXPECT_EQ(receive(*sut, *frame, decoder, message), ReceiveStatus::EMPTY);
}

TEST(MessageReceive, MalformedFrameIsCountedAndTheNextGoodFrameIsStillReceived) {
  auto sut = std::make_unique<SpscRing<256>>();
  auto frame = std::make_unique<ReceivedFrame>();
  MessageDecoder decoder;
  ASSERT_EQ(send(*sut, Stop{}), PushStatus::OK);
  ASSERT_EQ(send(*sut, AskLastCommand{}), PushStatus::OK);
  // A corrupt producer: the first frame's header claims an impossible size. The ring is three control lines, then
  // the slots (its static_asserts), and a slot's header follows its 8-byte sequence.
  const std::uint32_t impossible = max_message_payload + 1;
  std::memcpy(reinterpret_cast<std::byte*>(sut.get()) + 3 * cache_line_size + sizeof(std::uint64_t) +
                  offsetof(FrameHeader, size),
              &impossible, sizeof impossible);
  Message message;
  ASSERT_EQ(receive(*sut, *frame, decoder, message), ReceiveStatus::OK);
  EXPECT_TRUE(std::holds_alternative<AskLastCommand>(message));
  EXPECT_EQ(sut->malformed_count(), 1U);
  EXPECT_EQ(sut->refused_count(), 0U);
}

TEST_F(MessageRoundTrip, LargestCommandSpansManySlotsAndArrivesWhole) {
  const std::string program(max_command_path, 'p');
  const std::string position(max_command_path, 'q');
  const auto result = round_trip(Command{1, "p", "MOVE", program, position, ""});
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(std::get<Command>(result.message).program, program);
  EXPECT_EQ(std::get<Command>(result.message).position, position);
}

TEST(MessageEncode, CommandWithTooLongPathIsTooLarge) {
  auto ring = std::make_unique<SpscRing<256>>();
  const std::string program(max_command_path + 1, 'p');
  EXPECT_EQ(send(*ring, Command{1, "p", "MOVE", program, "", ""}), PushStatus::TOO_LARGE);
  const std::string place(max_command_name + 1, 'x');
  EXPECT_EQ(send(*ring, Command{1, place, "MOVE", "", "", ""}), PushStatus::TOO_LARGE);
}

TEST(MessageDecoder, CommandWithOddParameterFieldsIsRefused) {
  auto ring = std::make_unique<SpscRing<256>>();
  auto frame = std::make_unique<ReceivedFrame>();
  const std::string three_fields("a\0b\0c\0", 6);  // a key without its value
  ASSERT_EQ(send(*ring, Command{1, "p", "MOVE", "", "", three_fields}), PushStatus::OK);
  ASSERT_EQ(ring->try_pop(*frame), PopStatus::OK);
  MessageDecoder sut;
  EXPECT_EQ(sut.decode(*frame).error, DecodeError::BAD_FIELD);
}

/// Builds a frame by hand.
std::unique_ptr<ReceivedFrame> frame_of(std::uint16_t type, std::uint16_t version,
                                        std::span<const std::byte> bytes) {
  auto frame = std::make_unique<ReceivedFrame>();
  frame->header = FrameHeader{type, version, static_cast<std::uint32_t>(bytes.size())};
  std::memcpy(frame->payload, bytes.data(), bytes.size());
  return frame;
}

TEST(MessageDecoder, UnknownTypeIsRefusedAndCounted) {
  MessageDecoder sut;
  const std::byte bytes[16] = {};
  EXPECT_EQ(sut.decode(*frame_of(42, message_layout_version, bytes)).error, DecodeError::UNKNOWN_TYPE);
  EXPECT_EQ(sut.decode(*frame_of(0, message_layout_version, bytes)).error, DecodeError::UNKNOWN_TYPE);
  EXPECT_EQ(sut.refused(), 2U);
  EXPECT_EQ(sut.refused(DecodeError::UNKNOWN_TYPE), 2U);
}

TEST(MessageDecoder, FormerHeartbeatTypeIsRefusedAsUnknown) {
  MessageDecoder sut;
  const std::byte bytes[16] = {};
  EXPECT_EQ(sut.decode(*frame_of(5, message_layout_version, bytes)).error, DecodeError::UNKNOWN_TYPE);
}

TEST(MessageDecoder, WrongVersionIsRefusedAndCounted) {
  MessageDecoder sut;
  const std::byte bytes[16] = {};
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::STATUS), 77, bytes)).error,
            DecodeError::WRONG_VERSION);
  EXPECT_EQ(sut.refused(DecodeError::WRONG_VERSION), 1U);
}

TEST(MessageDecoder, WrongSizeIsRefusedForEveryType) {
  MessageDecoder sut;
  const std::byte bytes[15] = {};
  const MessageType types[] = {MessageType::COMMAND,      MessageType::STATUS, MessageType::SIGNAL,
                               MessageType::SAMPLE,       MessageType::LAST_COMMAND, MessageType::STOP,
                               MessageType::ASK_LAST_COMMAND, MessageType::HOLD, MessageType::CONTINUE};
  for (const MessageType type : types) {
    EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(type), message_layout_version, bytes)).error,
              DecodeError::WRONG_SIZE)
        << static_cast<int>(type);
  }
  EXPECT_EQ(sut.refused(DecodeError::WRONG_SIZE), std::size(types));
}

TEST(MessageDecoder, CommandWhosePathSizesDisagreeWithTheFrameIsRefused) {
  MessageDecoder sut;
  std::byte bytes[32] = {};
  const std::uint16_t program_size = 100;  // but only 8 bytes follow the 24-byte wire struct
  std::memcpy(bytes + 12, &program_size, sizeof program_size);
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::COMMAND), message_layout_version, bytes)).error,
            DecodeError::WRONG_SIZE);
}

TEST(MessageDecoder, StatusWithUnknownKindIsRefused) {
  MessageDecoder sut;
  std::byte bytes[16] = {};
  bytes[8] = std::byte{9};  // the kind follows the 64-bit command id
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::STATUS), message_layout_version, bytes)).error,
            DecodeError::BAD_FIELD);
}

TEST(MessageDecoder, BooleanSignalThatIsNeitherZeroNorOneIsRefused) {
  MessageDecoder sut;
  std::byte bytes[16] = {};
  bytes[0] = std::byte{1};  // BOOLEAN
  const double value = 0.5;
  std::memcpy(bytes + 8, &value, sizeof value);
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::SIGNAL), message_layout_version, bytes)).error,
            DecodeError::BAD_FIELD);
}

TEST(MessageDecoder, SampleWhoseNameHoldsANulIsRefused) {
  MessageDecoder sut;
  std::byte bytes[16 + 8 + 3] = {};
  const std::uint16_t count = 1;
  const std::uint16_t name_size = 3;
  std::memcpy(bytes + 0, &count, sizeof count);
  std::memcpy(bytes + 2, &name_size, sizeof name_size);
  bytes[24] = std::byte{'a'};  // then "\0" and "b"
  bytes[26] = std::byte{'b'};
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::SAMPLE), message_layout_version, bytes)).error,
            DecodeError::BAD_FIELD);
  bytes[25] = std::byte{'c'};
  EXPECT_TRUE(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::SAMPLE), message_layout_version, bytes)).ok());
}

TEST(MessageEncode, SampleWithTooLongNameIsTooLarge) {
  auto ring = std::make_unique<SpscRing<256>>();
  const std::string name(max_sample_name + 1, 'n');
  EXPECT_EQ(send(*ring, Sample{0, {}, name}), PushStatus::TOO_LARGE);
}

TEST(MessageDecoder, RandomFramesNeverCrashAndAreEitherAcceptedOrCounted) {
  MessageDecoder sut;
  std::mt19937_64 random(3);
  auto frame = std::make_unique<ReceivedFrame>();
  for (int i = 0; i < 100000; ++i) {
    frame->header.type = static_cast<std::uint16_t>(random() % 10);
    frame->header.version = static_cast<std::uint16_t>(random() % 2 == 0 ? message_layout_version : random());
    frame->header.size = static_cast<std::uint32_t>(random() % 64);
    for (std::size_t b = 0; b < frame->header.size; ++b) {
      frame->payload[b] = static_cast<std::byte>(random());
    }
    (void)sut.decode(*frame);
  }
  EXPECT_EQ(sut.accepted() + sut.refused(), 100000U);
  EXPECT_GT(sut.refused(), 0U);
}

}  // namespace
}  // namespace cellnet::ipc
