// SPDX-License-Identifier: Apache-2.0
// `cellnet run`'s log: its levels, and a reader that does not read never holding up the cell.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>

#include "background_cellnet.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/runtime/journal_reader.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"
#include "unique_cell.hpp"

namespace cellnet::test {
namespace {

using Clock = std::chrono::steady_clock;

/// A token handed back and forth for ever, with no device to wait for: the cell fires as fast as it can
/// journal, tens of thousands of times a second, and with `--log-level trace` writes a line per firing.
const char* const SHUTTLE_NET = R"(net: shuttle
places:
  - {id: here, tokens: 1}
  - there
transitions:
  - {id: go, in: [here], out: [there]}
  - {id: back, in: [there], out: [here]}
)";

void write_shuttle_cell(const std::filesystem::path& dir, const std::string& cell) {
  write_file(dir, "net.yaml", SHUTTLE_NET);
  write_file(
      dir, "cell.yaml",
      "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
          "/lib]\ndevices:\n  - {name: timer, plugin: timer}\njournal: cell.journal\njournal_sync: batch\n");
}

/// The journal's firing count as a resume would read it.
std::uint64_t journaled_firings(const std::filesystem::path& dir) {
  auto loaded = net::load_net((dir / "net.yaml").string());
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.to_string();
  if (!loaded.ok()) return 0;
  const auto read = runtime::read_journal((dir / "cell.journal").string(), *net::compile(*loaded.net), false);
  EXPECT_TRUE(read.image.has_value()) << read.error;
  return read.image ? read.image->engine.firing_seq : 0;
}

/// Kills and reaps a child that a failed assertion left running.
struct ChildGuard {
  pid_t pid;
  bool reaped = false;
  ~ChildGuard() {
    if (reaped) return;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
};

/// Bytes waiting in a pipe.
int pending(int fd) {
  int bytes = 0;
  ::ioctl(fd, FIONREAD, &bytes);
  return bytes;
}

TEST(CliLog, ACellWhoseStdoutNobodyReadsKeepsFiringAndLosesNoJournalRecord) {
  const auto dir = scratch_dir();
  write_shuttle_cell(dir, unique_cell("log"));
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  const std::string binary = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  const pid_t child = fork();
  if (child == 0) {
    ::chdir(dir.c_str());
    const int err = ::open("stderr.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out[1], 1);
    ::dup2(err, 2);
    ::close(out[0]);
    execl(binary.c_str(), binary.c_str(), "run", "cell.yaml", "--log-level", "trace",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(out[1]);
  ChildGuard guard{child};
  // Wait (bounded) until the pipe is full, but for less than a line: from then on every write of the log
  // blocks.
  const int full = ::fcntl(out[0], F_GETPIPE_SZ) - 4096;
  const auto full_by = Clock::now() + std::chrono::seconds(30);
  while (pending(out[0]) < full && Clock::now() < full_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GE(pending(out[0]), full) << "the cell never filled its stdout";
  // Firings journaled while nobody reads the log: a cell whose engine waited on stdout would journal none.
  const auto journal_bytes = [&] { return std::filesystem::file_size(dir / "cell.journal"); };
  const auto before = journal_bytes();
  std::this_thread::sleep_for(std::chrono::seconds(10));
  const auto after = journal_bytes();
  EXPECT_GT(after, before + 20'000) << "the journal grew by " << after - before << " bytes in 10 s";

  // Stop the cell, then read everything it wrote: its summary comes last and is not among the lines dropped.
  ::kill(child, SIGTERM);
  std::string text;
  char buffer[65536];
  const auto read_by = Clock::now() + std::chrono::seconds(120);
  while (Clock::now() < read_by) {
    pollfd p{out[0], POLLIN, 0};
    if (::poll(&p, 1, 1000) <= 0) continue;
    const ssize_t n = ::read(out[0], buffer, sizeof buffer);
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  guard.reaped = true;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << read_all(dir / "stderr.txt");

  std::smatch summary;
  ASSERT_TRUE(std::regex_search(text, summary, std::regex("summary: cell [^,]+, ([0-9]+) firings")))
      << text.substr(text.size() > 2000 ? text.size() - 2000 : 0);
  const std::uint64_t fired = std::stoull(summary[1]);
  EXPECT_EQ(journaled_firings(dir), fired) << "every firing is in the journal";
  // Every firing's line was written or counted as dropped: nothing is lost without a word.
  std::smatch dropped_line;
  const std::uint64_t dropped =
      std::regex_search(text, dropped_line, std::regex("summary: ([0-9]+) log lines dropped"))
          ? std::stoull(dropped_line[1])
          : 0;
  std::uint64_t fire_lines = 0;
  for (auto at = text.find("  fire "); at != std::string::npos; at = text.find("  fire ", at + 1))
    ++fire_lines;
  EXPECT_GE(fire_lines + dropped, fired) << fire_lines << " lines written, " << dropped << " dropped";
  EXPECT_LE(fire_lines + dropped, fired + 10) << "the other lines are the few of starting and stopping";
  // The writer's queue holds 16,384 lines and the pipe a few thousand more: a cell that fired well past both
  // while nobody read must have dropped some (on a slow machine it may not have fired that often).
  if (fired > 16384 + 65536 / 10 + 1000) {
    EXPECT_GT(dropped, 0U) << "a log nobody read dropped lines, and says so";
  }
  std::filesystem::remove(dir / "cell.journal");  // tens of megabytes
}

TEST(CliLog, ACellWhoseNetNeverRestsStillAnswersItsOperatorAndStops) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell("restless");
  write_shuttle_cell(dir, cell);
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  nlohmann::json status;
  ASSERT_TRUE(eventually([&] {
    const auto r = run_cellnet("status " + cell + " --json", dir);
    if (r.exit_code == 0) status = nlohmann::json::parse(r.out);
    return r.exit_code == 0 && status["firings"].get<std::uint64_t>() > 0;
  })) << run.out()
      << run.err();
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.err();
  EXPECT_NE(run.out().find("stopping on request"), std::string::npos) << run.out();
  std::filesystem::remove(dir / "cell.journal");
}

TEST(CliLog, TheLevelHidesTheLinesBelowIt) {
  const auto dir = scratch_dir();
  write_shuttle_cell(dir, unique_cell("level"));
  write_file(dir, "net.yaml", R"(net: once
places:
  - {id: here, tokens: 1}
  - {id: wait, action: {device: timer, command: wait, params: {interval: 0.001}}}
  - there
transitions:
  - {id: go, in: [here], out: [wait]}
  - {id: back, in: [wait], out: [there]}
)");
  const auto trace = run_cellnet("run cell.yaml --until-idle --log-level trace", dir);
  ASSERT_EQ(trace.exit_code, 0) << trace.err;
  EXPECT_NE(trace.out.find("fire go (firing 1)"), std::string::npos) << trace.out;
  EXPECT_NE(trace.out.find("up: net once"), std::string::npos) << trace.out;

  const auto debug = run_cellnet("run cell.yaml --until-idle --log-level debug", dir);
  ASSERT_EQ(debug.exit_code, 0) << debug.err;
  EXPECT_NE(debug.out.find("command 1 to timer: wait (place wait)"), std::string::npos) << debug.out;
  EXPECT_EQ(debug.out.find("fire go"), std::string::npos) << debug.out;

  const auto warn = run_cellnet("run cell.yaml --until-idle --log-level warn", dir);
  ASSERT_EQ(warn.exit_code, 0) << warn.err;
  EXPECT_EQ(warn.out.find("fire go"), std::string::npos) << warn.out;
  EXPECT_EQ(warn.out.find("up: net once"), std::string::npos) << warn.out;
  EXPECT_NE(warn.out.find("summary: cell"), std::string::npos) << "the summary always shows: " << warn.out;

  const auto from_env = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(from_env.out.find("fire go"), std::string::npos) << "info is the default: " << from_env.out;
  const auto env = run_cellnet("run cell.yaml --until-idle", dir, "CELLNET_LOG_LEVEL=trace");
  EXPECT_NE(env.out.find("fire go (firing 1)"), std::string::npos) << env.out;

  const auto bad = run_cellnet("run cell.yaml --log-level loud", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--log-level"), std::string::npos) << bad.err;
  const auto bad_env = run_cellnet("run cell.yaml --until-idle", dir, "CELLNET_LOG_LEVEL=loud");
  EXPECT_EQ(bad_env.exit_code, 2);
  EXPECT_NE(bad_env.err.find("CELLNET_LOG_LEVEL: 'loud' is not a log level"), std::string::npos)
      << bad_env.err;
}

}  // namespace
}  // namespace cellnet::test
