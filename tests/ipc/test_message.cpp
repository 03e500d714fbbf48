#include <gtest/gtest.h>

#include <cstring>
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
  const auto result = round_trip(Signal{0, SignalKind::NUMBER, 1.0, "parts_present"});
  ASSERT_TRUE(result.ok()) << to_string(result.error);
  EXPECT_EQ(std::get<Signal>(result.message).name, "parts_present");
}

TEST_F(MessageRoundTrip, StatusSignalSampleAndHeartbeatKeepTheirFields) {
  auto status = round_trip(Status{9, StatusKind::PROGRESS, 0, 0.5F});
  ASSERT_TRUE(status.ok());
  EXPECT_EQ(std::get<Status>(status.message).kind, StatusKind::PROGRESS);
  EXPECT_FLOAT_EQ(std::get<Status>(status.message).progress, 0.5F);

  auto signal = round_trip(Signal{4, SignalKind::NUMBER, -2.25, {}});
  ASSERT_TRUE(signal.ok());
  EXPECT_DOUBLE_EQ(std::get<Signal>(signal.message).value, -2.25);

  const double values[] = {1.0, 2.0, 3.5};
  auto sample = round_trip(Sample{5, 123456, values, "summary.parts_delivered"});
  ASSERT_TRUE(sample.ok());
  ASSERT_EQ(std::get<Sample>(sample.message).values.size(), 3U);
  EXPECT_DOUBLE_EQ(std::get<Sample>(sample.message).values[2], 3.5);
  EXPECT_EQ(std::get<Sample>(sample.message).name, "summary.parts_delivered");
  EXPECT_EQ(std::get<Sample>(sample.message).time_ns, 123456U);

  auto beat = round_trip(Heartbeat{99, 1234, 2});
  ASSERT_TRUE(beat.ok());
  EXPECT_EQ(std::get<Heartbeat>(beat.message).pid, 1234);

  auto last = round_trip(LastCommand{7, 2, false});
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(std::get<LastCommand>(last.message).seq, 7U);
  EXPECT_EQ(std::get<LastCommand>(last.message).state, 2U);
  EXPECT_FALSE(std::get<LastCommand>(last.message).first_attach);
  EXPECT_EQ(sut_.accepted(), 5U);
  EXPECT_EQ(sut_.refused(), 0U);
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

TEST(MessageDecoder, WrongVersionIsRefusedAndCounted) {
  MessageDecoder sut;
  const std::byte bytes[16] = {};
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::HEARTBEAT), 77, bytes)).error,
            DecodeError::WRONG_VERSION);
  EXPECT_EQ(sut.refused(DecodeError::WRONG_VERSION), 1U);
}

TEST(MessageDecoder, WrongSizeIsRefusedForEveryType) {
  MessageDecoder sut;
  const std::byte bytes[15] = {};
  for (std::uint16_t type = 1; type <= 6; ++type) {
    EXPECT_EQ(sut.decode(*frame_of(type, message_layout_version, bytes)).error, DecodeError::WRONG_SIZE)
        << type;
  }
  EXPECT_EQ(sut.refused(DecodeError::WRONG_SIZE), 6U);
}

TEST(MessageDecoder, CommandWhosePathSizesDisagreeWithTheFrameIsRefused) {
  MessageDecoder sut;
  std::byte bytes[24] = {};
  const std::uint16_t program_size = 100;  // but only 8 bytes follow
  std::memcpy(bytes + 8, &program_size, sizeof program_size);
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::COMMAND), message_layout_version, bytes)).error,
            DecodeError::WRONG_SIZE);
}

TEST(MessageDecoder, StatusWithUnknownKindIsRefused) {
  MessageDecoder sut;
  std::byte bytes[16] = {};
  bytes[4] = std::byte{9};
  EXPECT_EQ(sut.decode(*frame_of(static_cast<std::uint16_t>(MessageType::STATUS), message_layout_version, bytes)).error,
            DecodeError::BAD_FIELD);
}

TEST(MessageDecoder, BooleanSignalThatIsNeitherZeroNorOneIsRefused) {
  MessageDecoder sut;
  std::byte bytes[16] = {};
  bytes[4] = std::byte{1};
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
  std::memcpy(bytes + 4, &count, sizeof count);
  std::memcpy(bytes + 6, &name_size, sizeof name_size);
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
  EXPECT_EQ(send(*ring, Sample{1, 0, {}, name}), PushStatus::TOO_LARGE);
}

TEST(MessageDecoder, RandomFramesNeverCrashAndAreEitherAcceptedOrCounted) {
  MessageDecoder sut;
  std::mt19937_64 random(3);
  auto frame = std::make_unique<ReceivedFrame>();
  for (int i = 0; i < 100000; ++i) {
    frame->header.type = static_cast<std::uint16_t>(random() % 7);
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
