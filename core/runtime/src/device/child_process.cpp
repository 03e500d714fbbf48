// SPDX-License-Identifier: Apache-2.0
// posix_spawn and waitpid for the cell's child processes.
#include "device/child_process.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <thread>

extern char** environ;

namespace cellnet::runtime::detail {

pid_t spawn_child(const std::vector<std::string>& argv, std::string& error) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  // glibc's posix_spawn reports a failed exec as its own error, so no child is left to exit 127.
  const int rc = ::posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (rc != 0) {
    error = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

int exit_code_of(int wait_status) noexcept {
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
}

std::optional<int> try_reap(pid_t pid) noexcept {
  int status = 0;
  if (::waitpid(pid, &status, WNOHANG) != pid) return std::nullopt;
  return exit_code_of(status);
}

int kill_and_reap(pid_t pid) noexcept {
  ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return exit_code_of(status);
}

int reap_within(pid_t pid, std::chrono::milliseconds grace) noexcept {
  constexpr auto PERIOD = std::chrono::milliseconds(10);
  for (auto waited = std::chrono::milliseconds(0); waited < grace; waited += PERIOD) {
    if (const auto code = try_reap(pid)) return *code;
    std::this_thread::sleep_for(PERIOD);
  }
  if (const auto code = try_reap(pid)) return *code;
  return kill_and_reap(pid);
}

}  // namespace cellnet::runtime::detail
