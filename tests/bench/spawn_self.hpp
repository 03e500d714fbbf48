// SPDX-License-Identifier: Apache-2.0
#pragma once
// The other side of a two-process benchmark (bench_gate, bench_shared_transition): this binary again, started
// fresh so no DDS state crosses a fork.

#include <spawn.h>
#include <unistd.h>

#include <string>
#include <vector>

extern char** environ;

/// Starts this binary with `args` (after argv[0]); its pid, -1 when it could not be started.
inline pid_t spawn_self(const std::vector<std::string>& args) {
  std::string self(4096, '\0');
  const auto n = readlink("/proc/self/exe", self.data(), self.size());
  self.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  std::vector<std::string> all{self};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}
