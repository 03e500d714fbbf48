// SPDX-License-Identifier: Apache-2.0
// The marking journal: what is written reads back as the same engine state; damage is named, never replayed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cellnet/engine/engine.hpp"
#include "cellnet/runtime/journal_reader.hpp"
#include "cellnet/runtime/journal_writer.hpp"
#include "net_text.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

using engine::EngineState;
using runtime::JournalWriter;

const char* const TWO_STEP = R"(net: two_step
places:
  - {id: idle, tokens: 1}
  - id: move
    action: {device: arm, command: MOVE, timeout: 5}
  - id: wait
    action: {device: timer, command: wait}
  - done
transitions:
  - {id: go, in: [idle], out: [move], permissive: [start]}
  - {id: moved, in: [move], out: [wait]}
  - {id: finish, in: [wait], out: [done]}
)";

/// An engine whose every firing, command and change is journaled the way the supervisor does it: from the
/// outbox, after the engine ran.
class Journaled {
 public:
  Journaled(std::shared_ptr<const net::CompiledNet> net, const std::string& path, bool every = true)
      : net_(std::move(net)), sut(net_) {
    runtime::JournalSyncPolicy policy;
    policy.every = every;
    std::string error;
    journal = JournalWriter::start(path, policy, net_, "cell", 42, 1.0, sut.state(), error);
    EXPECT_NE(journal, nullptr) << error;
  }
  /// Fires what is enabled and journals the outbox.
  void run() {
    sut.run();
    write();
  }
  /// The write phase: a record per firing and per command, in the outbox's order.
  void write() {
    const auto events = sut.outbox();
    for (std::size_t i = 0; i < events.size(); ++i) {
      if (const auto* fired = std::get_if<engine::FiringEvent>(&events[i])) {
        journal->fired(fired->transition, sut.state(), engine::commands_of_firing(events.subspan(i + 1)));
      } else if (const auto* command = std::get_if<engine::CommandEvent>(&events[i])) {
        journal->command_sent(command->place, command->command_seq, net_->actions[command->action].device, sut.state());
      }
    }
    sut.clear_outbox();
  }
  void changed() {
    write();
    journal->changed(sut.state(), 0);
  }
  /// The operator's `start`.
  void start() { sut.set_signal(static_cast<net::SignalId>(net_->find_signal("start")), true); }

  std::shared_ptr<const net::CompiledNet> net_;
  engine::Engine sut;
  std::unique_ptr<JournalWriter> journal;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST(Journal, ReadBackGivesTheLastJournaledStateAndCommands) {
  const auto dir = scratch_dir();
  const auto net = compile_text(TWO_STEP);
  const std::string path = (dir / "cell.journal").string();
  Journaled cell(net, path);
  cell.start();
  cell.sut.advance_time(1.5);
  cell.run();
  cell.changed();
  const engine::EngineState expected = cell.sut.state();

  const auto read = runtime::read_journal(path, *net, false);
  ASSERT_TRUE(read.image) << read.error;
  EXPECT_TRUE(read.image->engine == expected);
  EXPECT_EQ(read.image->clock_origin_ns, 42);
  EXPECT_EQ(read.image->commands_per_device.at("arm"), 1U);
  const auto move = static_cast<net::PlaceId>(std::find(net->place_ids.begin(), net->place_ids.end(), "move") -
                                               net->place_ids.begin());
  EXPECT_EQ(read.image->engine.running_command[move], 1U);
  EXPECT_EQ(read.image->running_device.at(move), "arm");
  ASSERT_EQ(read.image->engine.timeouts.size(), 1U);
  EXPECT_DOUBLE_EQ(read.image->engine.timeouts[0].at, 6.5);
  EXPECT_TRUE(read.image->unsent.empty());
}

TEST(Journal, ARestoredEngineGoesOnExactlyAsTheOriginal) {
  const auto dir = scratch_dir();
  const auto net = compile_text(TWO_STEP);
  const std::string path = (dir / "cell.journal").string();
  Journaled cell(net, path);
  cell.start();
  cell.run();
  cell.changed();
  const auto read = runtime::read_journal(path, *net, false);
  ASSERT_TRUE(read.image) << read.error;
  engine::Engine resumed(net);
  resumed.restore(read.image->engine);
  for (engine::Engine* e : {&cell.sut, &resumed}) {
    e->report_status(1, engine::CommandStatus::DONE, 1);
    e->run();
  }
  EXPECT_TRUE(resumed.state() == cell.sut.state());
  EXPECT_EQ(resumed.running_command(2), 2U) << "the next command continues the journaled numbering";
}

TEST(Journal, AFiringWhoseCommandWasNotJournaledLeavesItsPlaceUnsent) {
  const auto dir = scratch_dir();
  const auto net = compile_text(TWO_STEP);
  const std::string path = (dir / "cell.journal").string();
  {
    Journaled cell(net, path);
    cell.start();
    cell.changed();
    cell.run();
  }
  // Cut the last record (the command of `move`): the crash came between the firing and the command.
  std::string text = read_text(path);
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  write_text(path, text);
  const auto read = runtime::read_journal(path, *net, false);
  ASSERT_TRUE(read.image) << read.error;
  ASSERT_EQ(read.image->unsent.size(), 1U);
  EXPECT_EQ(net->place_ids[read.image->unsent[0]], "move");
  EXPECT_EQ(read.image->engine.running_command[read.image->unsent[0]], 0U);
}

class DamagedJournal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir();
    net_ = compile_text(TWO_STEP);
    path_ = (dir_ / "cell.journal").string();
    Journaled cell(net_, path_);
    cell.start();
    cell.changed();
    cell.run();
    cell.sut.report_status(1, engine::CommandStatus::DONE, 1);
    cell.changed();
    cell.run();
    cell.changed();
    text_ = read_text(path_);
    std::istringstream lines(text_);
    for (std::string line; std::getline(lines, line);) lines_.push_back(line);
    ASSERT_GE(lines_.size(), 6U);
  }
  /// The state after the first `n` records, read from an undamaged copy.
  engine::EngineState state_after(std::size_t n) {
    std::string prefix;
    for (std::size_t i = 0; i < n; ++i) prefix += lines_[i] + "\n";
    const std::string copy = (dir_ / "prefix.journal").string();
    write_text(copy, prefix);
    auto read = runtime::read_journal(copy, *net_, false);
    EXPECT_TRUE(read.image) << read.error;
    return read.image ? read.image->engine : engine::EngineState{};
  }
  std::filesystem::path dir_;
  std::shared_ptr<const net::CompiledNet> net_;
  std::string path_;
  std::string text_;
  std::vector<std::string> lines_;
};

TEST_F(DamagedJournal, ATruncatedLastRecordIsRefusedNamingFileAndRecord) {
  write_text(path_, text_.substr(0, text_.size() - 7));
  const auto read = runtime::read_journal(path_, *net_, false);
  EXPECT_FALSE(read.image);
  const std::string where = path_ + ":" + std::to_string(lines_.size()) + ": journal record " +
                            std::to_string(lines_.size() - 1) + " is truncated";
  EXPECT_NE(read.error.find(where), std::string::npos) << read.error;
  EXPECT_NE(read.error.find("--resume-intact resumes from record " + std::to_string(lines_.size() - 2)),
            std::string::npos)
      << read.error;
}

TEST_F(DamagedJournal, WithResumeIntactATruncatedJournalEndsAtItsLastIntactRecord) {
  write_text(path_, text_.substr(0, text_.size() - 7));
  const auto read = runtime::read_journal(path_, *net_, true);
  ASSERT_TRUE(read.image) << read.error;
  EXPECT_EQ(read.image->records, lines_.size() - 1);
  EXPECT_NE(read.image->damage.find("is truncated"), std::string::npos);
  EXPECT_TRUE(read.image->engine == state_after(lines_.size() - 1));
}

TEST_F(DamagedJournal, AFlippedByteFailsTheChecksumOfItsRecord) {
  const std::size_t victim = 3;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < victim; ++i) offset += lines_[i].size() + 1;
  std::string damaged = text_;
  damaged[offset + 20] ^= 0x01;
  write_text(path_, damaged);
  const auto refused = runtime::read_journal(path_, *net_, false);
  EXPECT_FALSE(refused.image);
  EXPECT_NE(refused.error.find(path_ + ":4: journal record 3 is damaged: checksum"), std::string::npos)
      << refused.error;
  const auto intact = runtime::read_journal(path_, *net_, true);
  ASSERT_TRUE(intact.image) << intact.error;
  EXPECT_EQ(intact.image->records, victim);
  EXPECT_TRUE(intact.image->engine == state_after(victim)) << "never a marking the journal did not hold";
}

TEST_F(DamagedJournal, AMissingRecordIsNoticedByItsSequenceNumber) {
  std::string gap;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    if (i != 2) gap += lines_[i] + "\n";
  }
  write_text(path_, gap);
  const auto read = runtime::read_journal(path_, *net_, false);
  EXPECT_FALSE(read.image);
  EXPECT_NE(read.error.find("journal record 2 has sequence number 3: a record is missing or repeated"),
            std::string::npos)
      << read.error;
}

TEST_F(DamagedJournal, AJournalOfAnotherNetIsRefusedEvenWithResumeIntact) {
  std::string renamed = TWO_STEP;
  for (auto at = renamed.find("done"); at != std::string::npos; at = renamed.find("done")) renamed.replace(at, 4, "over");
  const auto other = compile_text(renamed);
  const auto read = runtime::read_journal(path_, *other, true);
  EXPECT_FALSE(read.image);
  EXPECT_NE(read.error.find("the journal was written for another net"), std::string::npos) << read.error;
}

TEST(Journal, AFreshStartKeepsThePreviousJournalAsOld) {
  const auto dir = scratch_dir();
  const auto net = compile_text(TWO_STEP);
  const std::string path = (dir / "cell.journal").string();
  write_text(path, "previous run\n");
  Journaled cell(net, path);
  EXPECT_EQ(read_text(path + ".old"), "previous run\n");
  EXPECT_TRUE(runtime::read_journal(path, *net, false).image);
}

}  // namespace
}  // namespace cellnet::test
