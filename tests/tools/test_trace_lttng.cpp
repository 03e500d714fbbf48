// SPDX-License-Identifier: Apache-2.0
// The LTTng-UST tracepoints of a running cell, read by a real lttng session and babeltrace2. Skipped, with the
// reason, when the build has no LTTng or no session daemon can run here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "run_command.hpp"

namespace cellnet::test {
namespace {

struct Shell {
  int exit_code;
  std::string out;
};

Shell shell(const std::string& command) {
  Shell result{-1, {}};
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) result.out += buffer;
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

TEST(CliLttng, ASessionSeesTheFiringsCommandsAndStatusesOfACell) {
#ifndef CELLNET_WITH_LTTNG
  GTEST_SKIP() << "this build has no LTTng-UST tracepoints (CELLNET_WITH_LTTNG off: liblttng-ust-dev missing)";
#else
  if (shell("command -v lttng && command -v babeltrace2 && command -v lttng-sessiond").exit_code != 0) {
    GTEST_SKIP() << "lttng-tools or babeltrace2 is not installed (tools/setup.sh installs them)";
  }
  // A session daemon may already run (one per machine for root): then it is used and left alone. One this
  // test starts, it stops again (its pid file is the daemon's own, in its run directory).
  const bool already_running = shell("pgrep -x lttng-sessiond").exit_code == 0;
  if (!already_running) shell("lttng-sessiond --daemonize");
  struct StopOurDaemon {
    bool ours;
    ~StopOurDaemon() {
      if (ours) shell("kill \"$(cat /var/run/lttng/lttng-sessiond.pid 2>/dev/null || cat \"$HOME/.lttng/lttng-sessiond.pid\")\"");
    }
  } stop_our_daemon{!already_running};
  const auto dir = scratch_dir();
  const std::string cell = "t" + std::to_string(getpid()) + "-lttng";
  const std::string session = "cellnet-" + cell;
  const auto created = shell("lttng create " + session + " --output='" + (dir / "lttng").string() + "'");
  if (created.exit_code != 0) {
    GTEST_SKIP() << "lttng-sessiond cannot run here: " << created.out;
  }
  ASSERT_EQ(shell("lttng enable-event --userspace --session " + session + " 'cellnet:*'").exit_code, 0);
  ASSERT_EQ(shell("lttng start " + session).exit_code, 0);
  write_file(dir, "net.yaml",
             "net: loop\nplaces:\n  - {id: idle, tokens: 1}\n  - {id: fuel, tokens: 5, capacity: 5}\n"
             "  - id: work\n    action: {device: timer, command: wait, params: {interval: 0.0}}\n"
             "transitions:\n  - {id: go, in: [idle, fuel], out: [work]}\n  - {id: back, in: [work], out: [idle]}\n");
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: timer, plugin: timer}\nautostart: true\n");
  const auto run = run_cellnet("run cell.yaml --until-idle", dir);
  shell("lttng stop " + session);
  shell("lttng destroy " + session);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto read = shell("babeltrace2 '" + (dir / "lttng").string() + "'");
  ASSERT_EQ(read.exit_code, 0) << read.out;
  // Only this test's cell counts: other cells may run on the machine meanwhile.
  std::string ours;
  std::size_t start = 0;
  while (start < read.out.size()) {
    const auto end = read.out.find('\n', start);
    const std::string line = read.out.substr(start, end - start);
    if (line.find("cell = \"" + cell + "\"") != std::string::npos) ours += line + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  EXPECT_EQ(count(ours, "cellnet:fire:"), 10U) << read.out;
  EXPECT_EQ(count(ours, "cellnet:command:"), 5U) << ours;
  EXPECT_EQ(count(ours, "cellnet:status:"), 5U) << ours;
  EXPECT_NE(ours.find("transition = \"go\""), std::string::npos) << ours;
#endif
}

}  // namespace
}  // namespace cellnet::test
