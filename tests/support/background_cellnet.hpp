// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs `build/bin/cellnet ARGS` in the background (a cell, a tracer), its output in files, optionally with a
// pipe to its stdin; the test signals it, waits for it with a generous limit, and reads what it wrote.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "run_command.hpp"

namespace cellnet::test {

/// One background `cellnet` process (or another program's: a test's server).
class BackgroundCellnet {
 public:
  /// Starts `cellnet args...` in `dir` (`program args...` when `program` is given), stdout and stderr to
  /// dir/NAME.out and dir/NAME.err.
  BackgroundCellnet(const std::vector<std::string>& args, const std::filesystem::path& dir, const std::string& name,
                    bool stdin_pipe = false, const std::string& program = {})
      : out_(dir / (name + ".out")), err_(dir / (name + ".err")) {
    int pipe_fds[2] = {-1, -1};
    if (stdin_pipe && ::pipe(pipe_fds) != 0) return;
    const std::string binary = program.empty() ? std::string(CELLNET_BINARY_DIR) + "/bin/cellnet" : program;
    pid_ = ::fork();
    if (pid_ == 0) {
      if (::chdir(dir.c_str()) != 0) _exit(126);
      const int out = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in = stdin_pipe ? pipe_fds[0] : ::open("/dev/null", O_RDONLY);
      ::dup2(out, 1);
      ::dup2(err, 2);
      ::dup2(in, 0);
      if (stdin_pipe) ::close(pipe_fds[1]);
      std::vector<char*> argv{const_cast<char*>(binary.c_str())};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      _exit(127);
    }
    if (stdin_pipe) {
      ::close(pipe_fds[0]);
      stdin_fd_ = pipe_fds[1];
    }
  }
  BackgroundCellnet(const BackgroundCellnet&) = delete;
  BackgroundCellnet& operator=(const BackgroundCellnet&) = delete;
  ~BackgroundCellnet() {
    if (stdin_fd_ >= 0) ::close(stdin_fd_);
    if (pid_ > 0 && exit_code_ == NOT_DONE) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  /// Sends a signal to the process.
  void signal(int number) const { ::kill(pid_, number); }
  /// Writes text to its stdin (only when started with stdin_pipe).
  bool write_stdin(const std::string& text) const {
    return stdin_fd_ >= 0 && ::write(stdin_fd_, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  }
  /// Waits for it to exit, up to `limit`; its exit code, 128+signal, or -1 when it did not exit in time.
  int wait(std::chrono::milliseconds limit = std::chrono::seconds(60)) {
    if (exit_code_ != NOT_DONE) return exit_code_;
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  [[nodiscard]] std::string out() const { return read_all(out_); }
  [[nodiscard]] std::string err() const { return read_all(err_); }
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  static constexpr int NOT_DONE = -1000;
  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int exit_code_ = NOT_DONE;
};

/// Polls `condition` every 10 ms until it holds or `limit` passes; true when it held.
inline bool eventually(const std::function<bool()>& condition,
                       std::chrono::milliseconds limit = std::chrono::seconds(30)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

/// True once the control socket of `cell` exists (the cell is up or coming up).
inline bool cell_socket_exists(const std::string& cell) {
  return std::filesystem::exists("/dev/shm/cellnet." + cell + ".sock");
}

}  // namespace cellnet::test
