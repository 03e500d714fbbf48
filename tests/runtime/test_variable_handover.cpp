// SPDX-License-Identifier: Apache-2.0
// A shared variable's value handed over with its mutex between the controllers of a split cell, each on a
// machine of its own (a table each), the messages delivered per sender in order but in any order between senders.
#include <gtest/gtest.h>

#include <array>
#include <deque>
#include <memory>

#include "cellnet/ipc/shared_variable.hpp"
#include "cellnet/net/load.hpp"
#include "split/variable_handover.hpp"

namespace cellnet::runtime::detail {
namespace {

constexpr std::size_t controllers = 3;
constexpr std::size_t owner = 0;  ///< owns the mutex place

struct Machines {
  std::array<std::unique_ptr<ipc::CellVariables>, controllers> tables;
  std::array<std::unique_ptr<VariableHandover>, controllers> ends;
  int cell = -1;
  /// What each controller was sent, per sender (a transport keeps only each sender's order).
  std::array<std::array<std::deque<ipc::GateUpdate>, controllers>, controllers> inbox;

  Machines() {
    for (std::size_t c = 0; c < controllers; ++c) {
      tables[c] = std::make_unique<ipc::CellVariables>();
      cell = tables[c]->define("pose", 0, 2 * sizeof(double));
      ends[c] = std::make_unique<VariableHandover>(c, controllers, *tables[c],
                                                   std::vector<VariableHandover::Guarded>{{cell, owner}});
    }
  }
  void send(std::size_t from, const std::vector<VariableHandover::Message>& messages) {
    for (const auto& [to, update] : messages) inbox[to][from].push_back(update);
  }
  /// Delivers everything `to` was sent by `from`; what it passes on goes out from it.
  void deliver(std::size_t from, std::size_t to) {
    std::vector<VariableHandover::Message> forward;
    while (!inbox[to][from].empty()) {
      EXPECT_TRUE(ends[to]->take(inbox[to][from].front(), forward));
      inbox[to][from].pop_front();
    }
    send(to, forward);
  }
  void write(std::size_t c, double x, double y) {
    tables[c]->set_holder(cell, 9);
    const std::array<double, 2> value{x, y};
    ASSERT_EQ(tables[c]->write(cell, 9, std::as_bytes(std::span(value))), ipc::VariableWriteStatus::OK);
    tables[c]->clear_holder(cell);
  }
  std::array<double, 2> value(std::size_t c) const {
    std::array<double, 2> out{};
    (void)tables[c]->read(cell, std::as_writable_bytes(std::span(out)));
    return out;
  }
};

TEST(VariableHandover, AValueReleasedOnOneMachineReachesEveryOtherThroughTheMutexOwner) {
  Machines sut;
  sut.write(1, 1.5, 2.5);
  sut.send(1, sut.ends[1]->release(sut.cell));
  EXPECT_TRUE(sut.inbox[2][1].empty()) << "a releaser that does not own the mutex sends to its owner only";
  sut.deliver(1, owner);
  EXPECT_EQ(sut.value(owner), (std::array<double, 2>{1.5, 2.5}));
  sut.deliver(owner, 2);
  EXPECT_EQ(sut.value(2), (std::array<double, 2>{1.5, 2.5}));
  EXPECT_TRUE(sut.inbox[1][owner].empty()) << "the owner passes it on to all but the releaser";
}

TEST(VariableHandover, AnOlderValueThatComesLateDoesNotReplaceANewerOne) {
  Machines sut;
  sut.write(owner, 1, 1);
  sut.send(owner, sut.ends[owner]->release(sut.cell));  // hand-over 1, to 1 and 2
  sut.deliver(owner, 1);
  sut.write(1, 2, 2);
  sut.send(1, sut.ends[1]->release(sut.cell));  // hand-over 2, to the owner
  sut.deliver(1, owner);                         // the owner passes 2 on to controller 2 ...
  ASSERT_EQ(sut.inbox[2][owner].size(), 2 * 5U) << "hand-over 1 then 2, each its number and four 32-bit words";
  sut.deliver(owner, 2);                         // ... behind 1, in the owner's order
  EXPECT_EQ(sut.value(2), (std::array<double, 2>{2, 2}));
  // A copy of hand-over 1 that comes now (another path, a resend after a rejoin) changes nothing.
  sut.write(owner, 1, 1);
  std::vector<VariableHandover::Message> forward;
  auto stale = sut.ends[owner]->release(sut.cell);  // hand-over 3 on the owner's table, renumbered 1 below
  for (auto& [to, update] : stale) {
    if ((update.link & 0xFFU) == 0) update.value = 1;
    if (to == 2) {
      EXPECT_TRUE(sut.ends[2]->take(update, forward));
    }
  }
  EXPECT_EQ(sut.value(2), (std::array<double, 2>{2, 2}));
  EXPECT_TRUE(forward.empty()) << "only the owner passes values on";
}

TEST(VariableHandover, AGateUpdateIsNoValueWord) {
  Machines sut;
  std::vector<VariableHandover::Message> forward;
  EXPECT_FALSE(sut.ends[owner]->take({3, 1}, forward));
  EXPECT_TRUE(forward.empty());
}

/// Two controllers and a mutex place `m` of `mutex_owner`'s, guarding `pose` and `extra` (none when empty).
net::Net mutex_net(const std::string& mutex_owner, const std::string& extra) {
  std::string text = R"(net: mutex
places:
  - {id: m, tokens: 1, mutex: true, controller: )" + mutex_owner + R"(}
  - {id: a_idle, tokens: 1, controller: left}
  - {id: a_write, controller: left, action: {device: a, command: WORK}}
  - {id: b_idle, tokens: 1, controller: right}
  - {id: b_read, controller: right, action: {device: b, command: CHECK}}
transitions:
  - {id: a_take, in: [a_idle, m], out: [a_write], controller: left}
  - {id: a_give, in: [a_write], out: [a_idle, m], controller: left}
  - {id: b_take, in: [b_idle, m], out: [b_read], controller: right}
  - {id: b_give, in: [b_read], out: [b_idle, m], controller: right}
variables:
  - {name: pose, doubles: 2, mutex: m}
)";
  if (!extra.empty()) text += "  - {name: " + extra + ", doubles: 1, mutex: m}\n";
  auto loaded = net::load_net_text(text, "mutex.yaml");
  EXPECT_TRUE(loaded.ok());
  return std::move(*loaded.net);
}

SplitPlan split_of(const net::Net& net) {
  CellConfig config;
  for (const char* name : {"a", "b"}) {
    DeviceConfig device;
    device.name = name;
    config.devices.push_back(device);
  }
  auto planned = plan_split(config, net);
  EXPECT_TRUE(planned.plan.has_value());
  return *planned.plan;
}

TEST(VariableHandover, AReloadThatGivesTheMutexPlaceToAnotherControllerSendsTheValueToItsNewOwner) {
  // left = 0 owns m; the reloaded net gives m to right = 1, keeps pose, drops `old` and brings `grip`.
  ipc::CellVariables left_table;
  ipc::CellVariables right_table;
  for (auto* table : {&left_table, &right_table}) {
    ASSERT_GE(table->define("pose", 0, 2 * sizeof(double)), 0);
    ASSERT_GE(table->define("old", 0, sizeof(double)), 0);
  }
  const net::Net before = mutex_net("left", "old");
  const SplitPlan old_plan = split_of(before);
  ASSERT_EQ(old_plan.find("left"), 0);
  VariableHandover left(0, 2, left_table, guarded_variables(before, old_plan, left_table));
  VariableHandover right(1, 2, right_table, guarded_variables(before, old_plan, right_table));
  const int pose = left_table.find("pose");
  ASSERT_EQ(left.release(pose).size(), 5U) << "the owner sends the value to every other: its number, four words";
  ASSERT_EQ(left.release(left_table.find("old")).size(), 3U);

  const net::Net after = mutex_net("right", "grip");
  const SplitPlan new_plan = split_of(after);
  for (auto* table : {&left_table, &right_table}) ASSERT_GE(table->define("grip", 0, sizeof(double)), 0);
  left.rebind(0, 2, guarded_variables(after, new_plan, left_table));
  right.rebind(1, 2, guarded_variables(after, new_plan, right_table));
  EXPECT_TRUE(left.release(left_table.find("old")).empty()) << "a variable the new net dropped is not handed over";

  // left writes pose and releases m: the value goes to right, the mutex place's owner now, which stores it.
  left_table.set_holder(pose, 9);
  const std::array<double, 2> value{3.5, 4.5};
  ASSERT_EQ(left_table.write(pose, 9, std::as_bytes(std::span(value))), ipc::VariableWriteStatus::OK);
  left_table.clear_holder(pose);
  std::vector<VariableHandover::Message> forward;
  const auto sent = left.release(pose);
  ASSERT_EQ(sent.size(), 5U);
  for (const auto& [to, update] : sent) {
    EXPECT_EQ(to, 1U);
    EXPECT_TRUE(right.take(update, forward));
  }
  std::array<double, 2> read{};
  (void)right_table.read(right_table.find("pose"), std::as_writable_bytes(std::span(read)));
  EXPECT_EQ(read, value);
  EXPECT_EQ(right_table.handovers(right_table.find("pose")), 2U) << "the kept variable keeps its hand-over count";
  EXPECT_TRUE(forward.empty()) << "two controllers: the owner has no one else to pass it on to";
  // The new variable is handed over too, from the new owner, numbered from the start as in a fresh net.
  const auto grip = right.release(right_table.find("grip"));
  ASSERT_EQ(grip.size(), 3U);
  EXPECT_EQ(grip[0].first, 0U);
  EXPECT_EQ(grip[0].second.value, 1U) << "the new variable's first hand-over";
}

}  // namespace
}  // namespace cellnet::runtime::detail
