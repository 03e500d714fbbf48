// SPDX-License-Identifier: Apache-2.0
#pragma once
// The memory bench_runtime shares with its relay devices (in its own process or in `cellnet device` processes):
// when a device emitted its last end status, and the gate-to-command latencies the receiving devices measured.

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <ctime>
#include <string>

namespace cellnet::bench {

/// Latencies one run keeps at most.
inline constexpr std::size_t gate_log_capacity = 100000;

/// One shared log: the devices of a cell take turns, so one command is outstanding at a time.
struct GateLog {
  std::atomic<std::uint64_t> last_emit_ns{0};  ///< CLOCK_MONOTONIC when a device emitted its end status; 0: none
  std::atomic<std::uint64_t> count{0};         ///< latencies written
  std::uint64_t latency_ns[gate_log_capacity];  ///< end status emitted -> next command taken by the other device
};

/// CLOCK_MONOTONIC in nanoseconds, the same in every process of the machine.
inline std::uint64_t monotonic_now_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::uint64_t>(now.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(now.tv_nsec);
}

/// Maps the log named `name` (a POSIX shm name, "/..."); creates and zeroes it when `create`. nullptr on failure.
inline GateLog* map_gate_log(const std::string& name, bool create) {
  const int fd = shm_open(name.c_str(), O_RDWR | (create ? O_CREAT | O_TRUNC : 0), 0600);
  if (fd < 0) return nullptr;
  if (create && ftruncate(fd, sizeof(GateLog)) != 0) {
    close(fd);
    return nullptr;
  }
  void* memory = mmap(nullptr, sizeof(GateLog), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (memory == MAP_FAILED) return nullptr;
  return static_cast<GateLog*>(memory);  // a zero-filled object of atomics and integers
}

}  // namespace cellnet::bench
