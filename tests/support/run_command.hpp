// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs the `cellnet` binary the way a user does and captures its exit code, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_paths.hpp"

namespace cellnet::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Runs `build/bin/cellnet ARGS` (ARGS already shell-quoted as needed) in `dir`, with `env` (`NAME=VALUE
/// ...`) added to its environment.
inline CommandResult run_cellnet(const std::string& args, const std::filesystem::path& dir,
                                 const std::string& env = {}) {
  const std::string binary = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  const auto out = dir / "stdout.txt";
  const auto err = dir / "stderr.txt";
  const std::string command = "cd '" + dir.string() + "' && " + (env.empty() ? "" : "env " + env + " ") +
                              "'" + binary + "' " + args + " >'" + out.string() + "' 2>'" + err.string() +
                              "' </dev/null";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_all(out);
  result.err = read_all(err);
  return result;
}

}  // namespace cellnet::test
