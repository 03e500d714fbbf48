// SPDX-License-Identifier: Apache-2.0
// Gate to command through the real supervisor (issue 5), and what tracing costs (issue 7).
//
//   BM_GateToCommand/ring_only: one ring, one-way: a thread pushes a stamped message every hold period; the
//     consumer waits as a device host does (ipc::cell_wait_policy, woken at least every step period).
//   BM_GateToCommand/in_process: run_cell on a thread with two relay devices on their own threads; the net
//     passes a token between them. A device emits the end status of its action; measured until the next
//     action's command reaches the other device (its take_command).
//   BM_GateToCommand/in_process_no_trace: the same with the supervisor's trace ring writes switched off.
//   BM_GateToCommand/process: the same with each relay device in its own `cellnet device` process.
//
// Counters: p50_ns, p90_ns, p99_ns, hops; ratio_p50 (to ring_only's p50) and, for in_process, trace_cost (its
// p50 over in_process_no_trace's). All four are measured once, in interleaved rounds (see measured()), so
// each ratio compares numbers of one run taken under the same load. The reported time is the p50.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/run.hpp"
#include "gate_log.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Each device holds its command this long, so the engine and the other device are asleep when the status
// comes: the latency measured is the wake-up path, not a spin that happened to be running.
constexpr double hold_s = 0.001;
constexpr double step_period_s = 0.001;
constexpr std::size_t hops = 2000;  // per variant, in `rounds` interleaved rounds
constexpr std::size_t rounds = 4;

struct Percentiles {
  double p50 = 0;
  double p90 = 0;
  double p99 = 0;
};

Percentiles percentiles(std::vector<std::uint64_t> v) {
  std::sort(v.begin(), v.end());
  return {static_cast<double>(v[v.size() / 2]), static_cast<double>(v[v.size() * 9 / 10]),
          static_cast<double>(v[v.size() * 99 / 100])};
}

void report(benchmark::State& state, const std::vector<std::uint64_t>& latencies) {
  const Percentiles p = percentiles(latencies);
  state.SetIterationTime(p.p50 * 1e-9);
  state.counters["p50_ns"] = p.p50;
  state.counters["p90_ns"] = p.p90;
  state.counters["p99_ns"] = p.p99;
  state.counters["hops"] = static_cast<double>(latencies.size());
}

/// Appends `count` one-way latencies of one ring, consumed the way a device host waits for its commands.
void measure_ring_only(std::size_t count, std::vector<std::uint64_t>& latencies) {
  cellnet::ipc::prepare_process_for_rings();
  auto ring = std::make_unique<cellnet::ipc::EndpointRing>();
  const std::size_t goal = latencies.size() + count;
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    cellnet::ipc::MessageDecoder decoder;
    auto frame = std::make_unique<cellnet::ipc::ReceivedFrame>();
    cellnet::ipc::Message message;
    while (latencies.size() < goal) {
      while (cellnet::ipc::receive(*ring, *frame, decoder, message) == cellnet::ipc::ReceiveStatus::OK) {
        latencies.push_back(cellnet::ipc::monotonic_ns() - std::get<cellnet::ipc::Sample>(message).time_ns);
      }
      ring->wait_for_message(cellnet::ipc::cell_wait_policy,
                             Clock::now() + std::chrono::microseconds(static_cast<int>(step_period_s * 1e6)));
    }
    done = true;
  });
  while (!done) {
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int>(hold_s * 1e6)));
    (void)cellnet::ipc::send(*ring, cellnet::ipc::Sample{cellnet::ipc::monotonic_ns(), {}, "beat"});
  }
  consumer.join();
}

enum class Variant { IN_PROCESS, IN_PROCESS_NO_TRACE, PROCESS };

/// Runs a two-device relay cell until `count` gate-to-command latencies are logged; empty on failure (why in
/// err).
std::vector<std::uint64_t> run_relay_cell(Variant variant, std::size_t count, std::string& err) {
  const std::string tag = variant == Variant::PROCESS      ? "proc"
                          : variant == Variant::IN_PROCESS ? "inproc"
                                                           : "notrace";
  const std::string cell = "b" + std::to_string(getpid()) + "-gate-" + tag;
  const std::string log_name = "/cellnet-bench-" + cell;
  const auto dir = std::filesystem::temp_directory_path() / ("cellnet-" + cell);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "net.yaml") << R"(net: relay
places:
  - {id: ready, tokens: 1}
  - id: at_a
    action: {device: a, command: RELAY}
  - id: at_b
    action: {device: b, command: RELAY}
transitions:
  - {id: begin, in: [ready], out: [at_a]}
  - {id: a_to_b, in: [at_a], out: [at_b]}
  - {id: b_to_a, in: [at_b], out: [at_a]}
)";
  const std::string mode = variant == Variant::PROCESS ? "process" : "in_process";
  const std::string plugin = std::string(CELLNET_BENCH_PLUGIN_DIR) + "/libcellnet_bench_relay.so";
  std::ostringstream params;
  params << "{log: " << log_name << ", hold_s: " << hold_s << "}";
  std::ofstream(dir / "cell.yaml") << "cell: " << cell << "\nnet: net.yaml\nplugin_dirs: ["
                                   << CELLNET_BENCH_PLUGIN_DIR
                                   << "]\nlimits: {step_period_s: " << step_period_s << ", heartbeat_s: 5}\n"
                                   << "devices:\n  - {name: a, plugin: " << plugin << ", mode: " << mode
                                   << ", params: " << params.str() << "}\n  - {name: b, plugin: " << plugin
                                   << ", mode: " << mode << ", params: " << params.str() << "}\n";
  auto* log = cellnet::bench::map_gate_log(log_name, true);
  if (log == nullptr) {
    err = "cannot create shm " + log_name;
    return {};
  }
  auto loaded = cellnet::runtime::load_cell_config((dir / "cell.yaml").string());
  if (!loaded.ok()) {
    err = loaded.diagnostics.to_string();
    return {};
  }
  cellnet::runtime::RunOptions options;
  options.device_program = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  options.trace_ring = variant != Variant::IN_PROCESS_NO_TRACE;
  std::ostringstream out;
  std::ostringstream errors;
  std::atomic<bool> ended{false};
  cellnet::runtime::Outcome outcome = cellnet::runtime::Outcome::OK;
  auto& requests = cellnet::runtime::stop_requests();
  requests.stop = false;
  std::thread supervisor([&] {
    outcome = cellnet::runtime::run_cell(*loaded.config, options, out, errors);
    ended = true;
  });
  // Slow on a loaded machine or under a debugger, never stuck: give up after a minute.
  const auto give_up = Clock::now() + std::chrono::seconds(60);
  while (log->count.load(std::memory_order_acquire) < count && Clock::now() < give_up && !ended) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  requests.stop = true;
  supervisor.join();
  requests.stop = false;
  std::vector<std::uint64_t> latencies(log->latency_ns,
                                       log->latency_ns + std::min<std::size_t>(log->count.load(), count));
  munmap(log, sizeof(cellnet::bench::GateLog));
  shm_unlink(log_name.c_str());
  std::filesystem::remove_all(dir);
  if (latencies.size() < count) {
    err = "the relay cell logged " + std::to_string(latencies.size()) + " of " + std::to_string(count) +
          " hops (" + (outcome == cellnet::runtime::Outcome::OK ? "stopped" : "failed") +
          "): " + errors.str() + out.str();
    return {};
  }
  return latencies;
}

/// Every variant's latencies, measured in interleaved rounds so that a change of the machine's load during
/// the run falls on all of them alike and the ratios compare like with like.
struct Measured {
  std::vector<std::uint64_t> ring_only, in_process, in_process_no_trace, process;
  std::string error;
};

const Measured& measured() {
  static const Measured all = [] {
    Measured m;
    const std::size_t per_round = hops / rounds;
    for (std::size_t round = 0; round < rounds && m.error.empty(); ++round) {
      measure_ring_only(per_round, m.ring_only);
      const Variant order[] = {Variant::IN_PROCESS_NO_TRACE, Variant::IN_PROCESS, Variant::PROCESS};
      for (std::size_t i = 0; i < 3 && m.error.empty(); ++i) {
        const Variant variant = order[(i + round) % 3];  // each variant runs first in some round
        auto latencies = run_relay_cell(variant, per_round, m.error);
        auto& into = variant == Variant::PROCESS      ? m.process
                     : variant == Variant::IN_PROCESS ? m.in_process
                                                      : m.in_process_no_trace;
        into.insert(into.end(), latencies.begin(), latencies.end());
      }
    }
    return m;
  }();
  return all;
}

void ring_only(benchmark::State& state) {
  for (auto _ : state) {
    if (!measured().error.empty()) {
      state.SkipWithError(measured().error.c_str());
      return;
    }
  }
  report(state, measured().ring_only);
}

void gate_to_command(benchmark::State& state, Variant variant) {
  for (auto _ : state) {
    if (!measured().error.empty()) {
      state.SkipWithError(measured().error.c_str());
      return;
    }
  }
  const Measured& m = measured();
  const auto& latencies = variant == Variant::PROCESS      ? m.process
                          : variant == Variant::IN_PROCESS ? m.in_process
                                                           : m.in_process_no_trace;
  report(state, latencies);
  const double p50 = percentiles(latencies).p50;
  state.counters["ratio_p50"] = p50 / percentiles(m.ring_only).p50;
  if (variant == Variant::IN_PROCESS)
    state.counters["trace_cost"] = p50 / percentiles(m.in_process_no_trace).p50;
}

}  // namespace

BENCHMARK(ring_only)
    ->Name("BM_GateToCommand/ring_only")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(gate_to_command, in_process_no_trace, Variant::IN_PROCESS_NO_TRACE)
    ->Name("BM_GateToCommand/in_process_no_trace")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(gate_to_command, in_process, Variant::IN_PROCESS)
    ->Name("BM_GateToCommand/in_process")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(gate_to_command, process, Variant::PROCESS)
    ->Name("BM_GateToCommand/process")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
