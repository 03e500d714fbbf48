// SPDX-License-Identifier: Apache-2.0
// The verbs people reach for (issue 17): `cellnet list` (running and stale cells), `cellnet stop`, `--json`
// of check, signal, ack and reload, diagnostics in the compilers' form, and `--version`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "live_cell.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;

const char* const NET = R"(net: lifecycle
places:
  - {id: idle, tokens: 1}
  - id: busy
    action: {device: timer, command: wait, params: {interval: 600}}
  - finished
transitions:
  - {id: go, in: [idle], out: [busy], permissive: [start]}
  - {id: finish, in: [busy], out: [finished]}
)";

/// One cell, run as a child process, up and answering when start() returns.
class LifecycleTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (pid_ > 0) stop_cell(pid_);
  }
  void start() {
    dir_ = scratch_dir();
    cell_ = unique_cell_name();
    write_file(dir_, "net.yaml", NET);
    write_file(dir_, "cell.yaml",
               "cell: " + cell_ + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                   "/lib]\ndevices:\n  - {name: timer, plugin: timer}\nautostart: false\nlimits: {heartbeat_s: 5}\n");
    pid_ = start_cell(dir_);
    ASSERT_GT(pid_, 0);
    const auto up = wait_for_status(cell_, dir_, [](const json& s) { return s.contains("marking"); });
    ASSERT_TRUE(up.contains("marking")) << read_all(dir_ / "run.err");
  }
  /// The row of `cellnet list --json` for `name`, or null.
  json listed(const std::string& name, const std::string& flags = "") {
    const auto r = run_cellnet("list --json " + flags, dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    if (r.exit_code != 0) return nullptr;
    for (const auto& row : json::parse(r.out)) {
      if (row["name"] == name) return row;
    }
    return nullptr;
  }
  /// Waits (bounded) for the child to exit; its exit code, or -1.
  int wait_exit(std::chrono::seconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  std::filesystem::path dir_;
  std::string cell_;
  pid_t pid_ = -1;
};

TEST_F(LifecycleTest, ListShowsTheRunningCellWithItsPidNetAndUptime) {
  start();
  const json row = listed(cell_);
  ASSERT_TRUE(row.is_object()) << "not listed: " << cell_;
  EXPECT_EQ(row["state"], "running");
  EXPECT_EQ(row["pid"], pid_);
  EXPECT_EQ(row["net"], "lifecycle");
  EXPECT_GE(row["uptime_s"].get<double>(), 0.0);
  EXPECT_TRUE(row["part_of"].is_null());
  EXPECT_EQ(row["parts"], json::array());
  EXPECT_EQ(row["socket"], "/dev/shm/cellnet." + cell_ + ".sock");
  const auto text = run_cellnet("list", dir_);
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("NAME"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(cell_), std::string::npos) << text.out;
}

TEST_F(LifecycleTest, StopEndsTheCellInOrderAndASecondStopExitsFive) {
  start();
  const auto r = run_cellnet("stop " + cell_ + " --timeout 60", dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("cell '" + cell_ + "' stopped (process " + std::to_string(pid_) + ")"), std::string::npos)
      << r.out;
  // stop returns once the process has ended, so it is there to be reaped now.
  int status = 0;
  ASSERT_EQ(::waitpid(pid_, &status, WNOHANG), pid_);
  pid_ = -1;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_all(dir_ / "run.err");
  const auto again = run_cellnet("stop " + cell_, dir_);
  EXPECT_EQ(again.exit_code, 5);
  EXPECT_NE(again.err.find("no running cell named '" + cell_ + "'"), std::string::npos) << again.err;
  EXPECT_TRUE(listed(cell_).is_null());
}

TEST_F(LifecycleTest, SignalAckAndReloadAnswerInJsonAndRefusalsToo) {
  start();
  auto r = run_cellnet("signal " + cell_ + " start=1 --json", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), (json{{"signal", "start"}, {"value", true}, {"held", false}}));
  r = run_cellnet("signal " + cell_ + " start=1 --force --json", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["signal"], "start");
  r = run_cellnet("signal " + cell_ + " start --release --json", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["signal"], "start");
  r = run_cellnet("signal " + cell_ + " nosuch=1 --json", dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(json::parse(r.out)["error"]["code"], "no_such_signal") << r.out;
  r = run_cellnet("ack " + cell_ + " timeout:busy --json", dir_);
  EXPECT_EQ(r.exit_code, 1);
  const json refused = json::parse(r.out);
  EXPECT_EQ(refused["error"]["code"], "not_raised") << r.out;
  EXPECT_NE(refused["error"]["message"].get<std::string>().find("timeout:busy"), std::string::npos) << r.out;
  write_file(dir_, "broken.yaml", "net: broken\nplaces: [idle]\ntransitions:\n  - {id: t, in: [nowhere]}\n");
  r = run_cellnet("reload " + cell_ + " broken.yaml --json", dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(json::parse(r.out)["error"].contains("message")) << r.out;
}

TEST(CliLifecycle, LiveVerbsInJsonSayNoSuchCellWithExitFive) {
  const auto dir = scratch_dir();
  const std::string cell = "nosuch" + std::to_string(getpid());
  for (const std::string& args : {"signal " + cell + " go=1 --json", "ack " + cell + " a --json"}) {
    const auto r = run_cellnet(args, dir);
    EXPECT_EQ(r.exit_code, 5) << args;
    EXPECT_EQ(json::parse(r.out)["error"]["code"], "no_such_cell") << args << ": " << r.out;
  }
  const auto stop = run_cellnet("stop " + cell, dir);
  EXPECT_EQ(stop.exit_code, 5);
  EXPECT_EQ(run_cellnet("stop " + cell + " --timeout -1", dir).exit_code, 2);
  EXPECT_EQ(run_cellnet("stop", dir).exit_code, 2);
}

TEST(CliLifecycle, ListReportsAStaleSocketAndCleanRemovesIt) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell_name();
  const std::string path = "/dev/shm/cellnet." + cell + ".sock";
  ASSERT_NO_FATAL_FAILURE(leave_stale_socket(path));
  ASSERT_TRUE(std::filesystem::exists(path));
  auto find = [&](const std::string& flags) {
    const auto r = run_cellnet("list --json " + flags, dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    for (const auto& row : json::parse(r.out)) {
      if (row["name"] == cell) return row;
    }
    return json(nullptr);
  };
  const json stale = find("");
  ASSERT_TRUE(stale.is_object());
  EXPECT_EQ(stale["state"], "stale");
  EXPECT_TRUE(stale["pid"].is_null());
  EXPECT_TRUE(std::filesystem::exists(path));
  const auto text = run_cellnet("list", dir);
  EXPECT_NE(text.out.find("`cellnet list --clean` removes it"), std::string::npos) << text.out;
  const json cleaned = find("--clean");
  ASSERT_TRUE(cleaned.is_object());
  EXPECT_EQ(cleaned["removed"], true);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(find("").is_null());
  std::filesystem::remove(path);
}

TEST(CliLifecycle, CheckJsonListsEveryDiagnosticWithFileLineColumnSeverity) {
  const auto dir = scratch_dir();
  write_file(dir, "good.yaml", NET);
  write_file(dir, "bad.yaml", "places: [a]\ntransitions:\n  - {id: t, in: [b]}\n");
  auto r = run_cellnet("check good.yaml bad.yaml --json", dir);
  EXPECT_EQ(r.exit_code, 1);
  const json list = json::parse(r.out);
  ASSERT_EQ(list.size(), 1U) << r.out;
  EXPECT_EQ(list[0], (json{{"file", "bad.yaml"},
                           {"line", 3},
                           {"column", 18},
                           {"severity", "error"},
                           {"message", "transition 't' input 'b' is not a place of this net"}}));
  r = run_cellnet("check good.yaml --json", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), json::array());
  // Bytes that are not UTF-8 in a message never make the JSON writer throw.
  write_file(dir, "latin.pnml", std::string("<pnml>\n<net id=\"n\" type=\"ptnet\"><page id=\"\xE9\"/>\n"));
  write_file(dir, "latin.yaml", std::string("places: [a]\ntransitions:\n  - {id: t, in: [caf\xE9]}\n"));
  for (const char* file : {"latin.pnml", "latin.yaml"}) {
    r = run_cellnet(std::string("check ") + file + " --json", dir);
    EXPECT_EQ(r.exit_code, 1) << file;
    EXPECT_TRUE(json::accept(r.out)) << file << ": " << r.out;
  }
}

TEST(CliLifecycle, CheckPrintsTheCompilersFormForProblemMatchers) {
  const auto dir = scratch_dir();
  write_file(dir, "bad.pnml", "<pnml>\n  <net id=\"n\" type=\"ptnet\"><page id=\"p\"><place/></page></net>\n</pnml>\n");
  const auto r = run_cellnet("check bad.pnml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "bad.pnml:2:41: error: <place> has no id\n");
}

TEST(CliLifecycle, VersionNamesTheProjectVersionAndTheGitRevision) {
  const auto r = run_cellnet("--version", scratch_dir());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("cellnet 0.1.0 (git ", 0), 0U) << r.out;
  EXPECT_NE(r.out.find(")"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace cellnet::test
