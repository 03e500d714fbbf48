// SPDX-License-Identifier: Apache-2.0
#pragma once
// The latency percentiles the ping-pong benchmarks report (bench_ipc, bench_gate).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

/// Records round trips (or what a benchmark derives from them) and reports the percentiles p50_ns, p99_ns.
class LatencyRecorder {
 public:
  explicit LatencyRecorder(std::int64_t expected) { samples_.reserve(static_cast<std::size_t>(expected)); }
  void add(std::chrono::steady_clock::duration round_trip) {
    samples_.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(round_trip).count());
  }
  void report(benchmark::State& state) {
    if (samples_.empty()) {
      return;
    }
    std::sort(samples_.begin(), samples_.end());
    const auto at = [&](double q) {
      return static_cast<double>(
          samples_[static_cast<std::size_t>(q * static_cast<double>(samples_.size() - 1))]);
    };
    state.counters["p50_ns"] = at(0.50);
    state.counters["p99_ns"] = at(0.99);
  }

 private:
  std::vector<std::int64_t> samples_;
};
