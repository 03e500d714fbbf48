// SPDX-License-Identifier: Apache-2.0
#pragma once
// Real processes for the ipc tests: fork a child that runs a function and _exits with its result.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"

namespace cellnet::ipc::testing {

/// A cell name no other test process uses: test name, pid and a counter.
inline std::string unique_cell(const std::string& what) {
  static std::atomic<int> counter{0};
  return "t" + what + "_" + std::to_string(getpid()) + "_" + std::to_string(counter.fetch_add(1));
}

/// The segment name for a unique cell.
inline std::string unique_segment(const std::string& what) {
  return segment_name(unique_cell(what));
}

/// Forks; the child runs body and _exits with its return value (never returns into gtest).
inline pid_t fork_child(const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    int code = 99;
    try {
      code = body();
    } catch (...) {
      code = 98;
    }
    _exit(code);
  }
  return pid;
}

/// A few words shared with forked children (MAP_SHARED | MAP_ANONYMOUS), for results and flags.
struct SharedWords {
  SharedWords() {
    void* memory = mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    words = new (memory) std::atomic<std::uint64_t>[8]();
  }
  ~SharedWords() { munmap(words, 4096); }
  SharedWords(const SharedWords&) = delete;
  SharedWords& operator=(const SharedWords&) = delete;
  std::atomic<std::uint64_t>& operator[](std::size_t i) { return words[i]; }
  std::atomic<std::uint64_t>* words;
};

/// Waits for a child; its exit code, or 128 + signal.
inline int wait_child(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) {
    return -1;
  }
  if (WIFEXITED(status)) {
    return WEXITSTATUS(status);
  }
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

/// Creates a fresh segment for a test, or fails the test.
inline CellSegment make_segment(const std::string& name, unsigned mode = 0600) {
  SegmentOptions options;
  options.name = name;
  options.cell = name;
  options.mode = mode;
  auto created = CellSegment::create(options);
  if (!created.ok()) {
    ADD_FAILURE() << created.error().message;
    std::abort();
  }
  return std::move(created).value();
}

/// Scales long runs down under sanitizers (they are 10-50x slower; the property tested does not depend on
/// count).
inline std::uint64_t scaled(std::uint64_t count) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return count / 10;
#else
  if (const char* scale = std::getenv("CELLNET_IPC_TEST_DIVISOR")) {
    const auto divisor = std::strtoull(scale, nullptr, 10);
    return divisor > 0 ? count / divisor : count;
  }
  return count;
#endif
}

/// True when built with a sanitizer (tests widen their time limits).
constexpr bool under_sanitizer() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return true;
#else
  return false;
#endif
}

}  // namespace cellnet::ipc::testing
