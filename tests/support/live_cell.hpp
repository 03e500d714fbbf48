// SPDX-License-Identifier: Apache-2.0
#pragma once
// A cell run by `cellnet run` as a child process of the test, and polling its status, for live tests.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "run_command.hpp"

namespace cellnet::test {

/// A unique cell name per test and process (<= 48 chars), so tests can run in parallel and after a crash.
inline std::string unique_cell_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string("t") + std::to_string(getpid()) + "-" + std::string(info->name()).substr(0, 30);
}

/// Leaves a control socket at `path` that nobody listens on, with no segment beside it: what a cell killed with
/// SIGKILL leaves behind. Call it under ASSERT_NO_FATAL_FAILURE.
inline void leave_stale_socket(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(path.size(), sizeof address.sun_path);
  std::copy(path.begin(), path.end(), address.sun_path);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  ::close(fd);
}

/// Starts `cellnet run cell.yaml` in dir (stdout to run.log, stderr to run.err); returns its pid.
inline pid_t start_cell(const std::filesystem::path& dir) {
  const std::string binary = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  const pid_t child = fork();
  if (child == 0) {
    if (::chdir(dir.c_str()) != 0) _exit(126);
    std::freopen("run.log", "w", stdout);
    std::freopen("run.err", "w", stderr);
    execl(binary.c_str(), binary.c_str(), "run", "cell.yaml", static_cast<char*>(nullptr));
    _exit(127);
  }
  return child;
}

/// Stops a cell started by start_cell (SIGTERM) and returns its exit code (-1 when it did not exit).
inline int stop_cell(pid_t cell) {
  kill(cell, SIGTERM);
  int status = 0;
  waitpid(cell, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Polls `cellnet status --json` until `ready` holds or 120 s pass (a loaded machine, the sanitizers, a test whose
/// action lasts 30 s); returns the last status (null when none answered).
template <typename Ready>
nlohmann::json wait_for_status(const std::string& cell, const std::filesystem::path& dir, Ready ready) {
  nlohmann::json status;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto r = run_cellnet("status " + cell + " --json", dir);
    if (r.exit_code == 0) {
      status = nlohmann::json::parse(r.out);
      if (ready(status)) return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return status;
}

}  // namespace cellnet::test
