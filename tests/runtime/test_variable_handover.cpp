// SPDX-License-Identifier: Apache-2.0
// A shared variable's value handed over with its mutex between the controllers of a split cell, each on a
// machine of its own (a table each), the messages delivered per sender in order but in any order between senders.
#include <gtest/gtest.h>

#include <array>
#include <deque>
#include <memory>

#include "cellnet/ipc/shared_variable.hpp"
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

}  // namespace
}  // namespace cellnet::runtime::detail
