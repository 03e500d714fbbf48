// SPDX-License-Identifier: Apache-2.0
// The command router alone: an engine and real rings (EndpointChannels on the heap), no cell around them.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>

#include "cellnet/plugin/device_abi.h"
#include "net_text.hpp"
#include "supervisor/command_router.hpp"

namespace cellnet::runtime::detail {
namespace {

const char* const TWO_DEVICES = R"(
places:
  - {id: idle, tokens: 1}
  - {id: move, action: {device: arm, command: MOVE}}
  - {id: grasp, action: {device: gripper, command: CLOSE}}
  - done
  - recovered
transitions:
  - {id: go, in: [idle], out: [move, grasp]}
  - {id: finish, in: [move, grasp], out: [done]}
  - {id: recover, in: [move], out: [recovered], permissive: ["failed:move", arm.lost]}
)";

/// A router between an engine of TWO_DEVICES and two devices' rings, with what it logs.
class CommandRouterTest : public ::testing::Test {
 protected:
  CommandRouterTest()
      : engine(net),
        log(out, clock, LogLevel::INFO),
        sut(engine, {{"arm", arm.get()}, {"gripper", gripper.get()}}, log, trace) {}

  /// What the router logged so far.
  std::string logged() const {
    log.wait_written();
    return out.str();
  }
  net::PlaceId place(const std::string& id) const {
    return static_cast<net::PlaceId>(engine.net().find_place(id));
  }
  bool signal(const std::string& name) const {
    return engine.signal(static_cast<net::SignalId>(engine.net().find_signal(name)));
  }

  /// The write phase as the supervisor runs it, for commands: each goes to its device.
  void write_commands() {
    for (std::size_t i = 0; i < engine.outbox().size(); ++i) {
      if (const auto* command = std::get_if<engine::CommandEvent>(&engine.outbox()[i])) sut.send(*command);
    }
    engine.clear_outbox();
  }
  /// Fires what is enabled and sends its commands.
  void run() {
    engine.run();
    write_commands();
  }
  /// The next message on a device's ring.
  std::optional<ipc::Message> next_to(ipc::EndpointChannel& device) {
    ipc::Message message;
    if (ipc::receive(device.to_device, *frame, decoder, message) != ipc::ReceiveStatus::OK)
      return std::nullopt;
    return message;
  }
  /// The statuses the engine took since the last call.
  std::vector<engine::StatusEvent> statuses() {
    std::vector<engine::StatusEvent> out_statuses;
    for (const auto& e : engine.outbox()) {
      if (const auto* s = std::get_if<engine::StatusEvent>(&e)) out_statuses.push_back(*s);
    }
    engine.clear_outbox();
    return out_statuses;
  }
  /// An engine that goes on from this one's state, as a resumed cell's does, with its router.
  std::unique_ptr<CommandRouter> resumed(engine::Engine& restored) {
    restored.restore(engine.state());
    auto router = std::make_unique<CommandRouter>(
        restored, std::vector<CommandRouter::Device>{{"arm", arm.get()}, {"gripper", gripper.get()}}, log,
        trace);
    router->restore_commands();
    return router;
  }

  std::shared_ptr<const net::CompiledNet> net = test::compile_text(TWO_DEVICES);
  std::unique_ptr<ipc::EndpointChannel> arm = std::make_unique<ipc::EndpointChannel>();
  std::unique_ptr<ipc::EndpointChannel> gripper = std::make_unique<ipc::EndpointChannel>();
  engine::Engine engine;
  std::ostringstream out;
  CellClock clock{1.0};
  CellLog log;
  CellTrace trace{nullptr, "cell"};
  CommandRouter sut;
  ipc::MessageDecoder decoder;
  std::unique_ptr<ipc::ReceivedFrame> frame = std::make_unique<ipc::ReceivedFrame>();
};

TEST_F(CommandRouterTest, EachCommandReachesItsDeviceByNameWithTheEnginesSeq) {
  run();
  const auto to_arm = next_to(*arm);
  ASSERT_TRUE(to_arm && std::holds_alternative<ipc::Command>(*to_arm));
  const auto& command = std::get<ipc::Command>(*to_arm);
  EXPECT_EQ(command.command, "MOVE");
  EXPECT_EQ(command.place, "move");
  EXPECT_EQ(command.command_id, engine.running_command(place("move")));
  const auto to_gripper = next_to(*gripper);
  ASSERT_TRUE(to_gripper && std::holds_alternative<ipc::Command>(*to_gripper));
  EXPECT_EQ(std::get<ipc::Command>(*to_gripper).command, "CLOSE");
  EXPECT_EQ(sut.commands_per_device().at("arm"), 1U);
  EXPECT_EQ(sut.command_of(0)->first, place("move"));
}

TEST_F(CommandRouterTest, StatusEndsItsCommandOnceAndALateOrUnknownOneIsIgnored) {
  run();
  const std::uint64_t seq = engine.running_command(place("move"));
  ASSERT_EQ(ipc::send(arm->to_engine, ipc::Status{seq, ipc::StatusKind::DONE, 0.0F, {}}),
            ipc::PushStatus::OK);
  ASSERT_EQ(ipc::send(arm->to_engine, ipc::Status{seq, ipc::StatusKind::DONE, 0.0F, {}}),
            ipc::PushStatus::OK);
  ASSERT_EQ(ipc::send(arm->to_engine, ipc::Status{999, ipc::StatusKind::FAILED, 0.0F, "no such command"}),
            ipc::PushStatus::OK);
  EXPECT_TRUE(sut.drain());
  const auto taken = statuses();
  ASSERT_EQ(taken.size(), 1U) << "the repeated and the unknown status end nothing";
  EXPECT_EQ(taken[0].place, place("move"));
  EXPECT_EQ(taken[0].command_seq, seq);
  EXPECT_EQ(sut.take_ending_message(999), "") << "an unknown command's message is not kept";
  EXPECT_EQ(engine.running_command(place("move")), 0U);
  EXPECT_TRUE(signal("done:move"));
  EXPECT_NE(engine.running_command(place("grasp")), 0U) << "the other device's command still runs";
}

TEST_F(CommandRouterTest, DeviceSignalReachesTheEngineByItsDeviceName) {
  ASSERT_EQ(ipc::send(arm->to_engine, ipc::Signal{ipc::SignalKind::NUMBER, 1.0, "lost"}),
            ipc::PushStatus::OK);
  ASSERT_EQ(ipc::send(arm->to_engine, ipc::Signal{ipc::SignalKind::NUMBER, 1.0, "unknown"}),
            ipc::PushStatus::OK);
  EXPECT_TRUE(sut.drain());
  EXPECT_TRUE(signal("arm.lost"));
  EXPECT_EQ(sut.unknown_signals(), 1U);
}

TEST_F(CommandRouterTest, LostDeviceFailsOnlyItsOwnCommandsAndRaisesItsLostSignal) {
  run();
  sut.device_lost(0, "no heartbeat");
  const auto taken = statuses();
  ASSERT_EQ(taken.size(), 1U);
  EXPECT_EQ(taken[0].place, place("move"));
  EXPECT_EQ(taken[0].status, engine::CommandStatus::FAILED);
  EXPECT_TRUE(signal("failed:move"));
  EXPECT_EQ(sut.take_ending_message(taken[0].command_seq), "device arm lost: no heartbeat");
  EXPECT_TRUE(signal("arm.lost"));
  EXPECT_NE(engine.running_command(place("grasp")), 0U);
  sut.device_attached(0);
  EXPECT_FALSE(signal("arm.lost")) << "lowered when it attaches again";
}

TEST_F(CommandRouterTest, RestoredCommandIsSentAgainOnlyWhenItsDeviceNeverReceivedIt) {
  run();
  const std::uint64_t move_seq = engine.running_command(place("move"));
  const std::uint64_t grasp_seq = engine.running_command(place("grasp"));
  while (next_to(*arm) || next_to(*gripper)) {
  }
  engine::Engine restored(net);
  auto router = resumed(restored);
  router->device_attached(0);
  router->device_attached(1);
  EXPECT_FALSE(router->all_answered());
  const auto ask = next_to(*arm);
  ASSERT_TRUE(ask && std::holds_alternative<ipc::AskLastCommand>(*ask));
  // The arm never got its command; the gripper finished its own meanwhile.
  ASSERT_EQ(ipc::send(arm->to_engine,
                      ipc::LastCommand{move_seq - 1, static_cast<std::uint8_t>(CELLNET_COMMAND_DONE), false}),
            ipc::PushStatus::OK);
  ASSERT_EQ(ipc::send(gripper->to_engine,
                      ipc::LastCommand{grasp_seq, static_cast<std::uint8_t>(CELLNET_COMMAND_DONE), false}),
            ipc::PushStatus::OK);
  EXPECT_TRUE(router->drain());
  EXPECT_TRUE(router->all_answered());
  const auto again = next_to(*arm);
  ASSERT_TRUE(again && std::holds_alternative<ipc::Command>(*again));
  EXPECT_EQ(std::get<ipc::Command>(*again).command_id, move_seq) << "the same command, not a new one";
  EXPECT_EQ(restored.running_command(place("move")), move_seq);
  EXPECT_EQ(restored.running_command(place("grasp")), 0U) << "done meanwhile";
  EXPECT_NE(logged().find("never received command"), std::string::npos) << logged();
}

TEST_F(CommandRouterTest, RestoredCommandWhoseDeviceNeverAnswersFails) {
  run();
  engine::Engine restored(net);
  auto router = resumed(restored);
  router->fail_unanswered();
  EXPECT_EQ(restored.running_command(place("move")), 0U);
  EXPECT_TRUE(restored.signal(static_cast<net::SignalId>(restored.net().find_signal("failed:move"))));
  EXPECT_NE(logged().find("did not say what became of command"), std::string::npos) << logged();
}

TEST_F(CommandRouterTest, CommandToADeviceThatDrainsNothingFailsAndIsCounted) {
  // Fill the arm's ring, as a device that hangs would leave it.
  while (ipc::send(arm->to_device, ipc::Stop{}) == ipc::PushStatus::OK) {
  }
  run();
  EXPECT_EQ(sut.dropped(), 1U);
  EXPECT_EQ(engine.running_command(place("move")), 0U);
  EXPECT_TRUE(signal("failed:move"));
}

}  // namespace
}  // namespace cellnet::runtime::detail
