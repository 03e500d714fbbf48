// SPDX-License-Identifier: Apache-2.0
// One-way latency of a split cell's gate message between two processes (issue 15), ping-pong halved:
//
//   BM_GateMessage/shm:     through ShmGateTransport (the shared-memory rings);
//   BM_GateMessage/dds:     through DdsGateTransport (Cyclone DDS, loopback-only configuration);
//   BM_GateMessage/dds_raw: a bare Cyclone write/take of the same payload with the same QoS (reliable, keep-all,
//                           volatile), the floor DdsGateTransport is measured against (goal: within 1.2 times).
//
// Counters p50_ns and p99_ns are one-way (half the round trip). Every side busy-polls. The echoing side is this
// binary again (`--gate-echo KIND CELL`), started fresh so no DDS state crosses a fork.

#include <benchmark/benchmark.h>
#include <dds/dds.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cellnet/ipc/dds_gate_transport.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "gate_message.h"
#include "latency_recorder.hpp"
#include "spawn_self.hpp"

namespace {

using cellnet::ipc::GateTransport;
using cellnet::ipc::GateUpdate;
using Clock = std::chrono::steady_clock;

constexpr std::int64_t round_trips = 5'000;
constexpr std::uint32_t stop_value = 0xFFFFFFFFU;
const std::vector<std::string> controllers{"ping", "pong"};

cellnet::ipc::DdsSettings bench_settings() {
  cellnet::ipc::DdsSettings settings;
  settings.domain = 1 + static_cast<std::uint32_t>(getpid() % 200);
  return settings;
}

/// Starts this binary as the echoing side; its pid.
pid_t start_echo(const std::string& kind, const std::string& cell, std::uint32_t domain) {
  return spawn_self({"--gate-echo", kind, cell, std::to_string(domain)});
}

/// Waits (busy) for the next update; false after 10 s without one.
bool await(GateTransport& transport, GateUpdate& update) {
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (!transport.receive(update)) {
    transport.flush();
    if (Clock::now() > deadline) return false;
  }
  return true;
}

/// The echo of a transport: sends every update back until the stop value.
int echo_transport(GateTransport& transport) {
  for (;;) {
    GateUpdate update;
    if (!await(transport, update)) return 1;  // the pinging side is gone
    if (update.value == stop_value) return 0;
    transport.send(0, update);
    transport.flush();
  }
}

std::unique_ptr<GateTransport> open_transport(const std::string& kind, const std::string& cell, std::size_t me,
                                              std::uint32_t domain) {
  if (kind == "shm") {
    auto shm = cellnet::ipc::ShmGateTransport::open(cell, controllers, me);
    return shm ? std::move(shm).value() : nullptr;
  }
  auto settings = bench_settings();
  settings.domain = domain;
  auto dds = cellnet::ipc::DdsGateTransport::open(cell, controllers, me, settings, {});
  return dds ? std::move(dds).value() : nullptr;
}

void gate_message(benchmark::State& state, const std::string& kind) {
  const std::string cell = "bench" + std::to_string(getpid()) + kind;
  const std::uint32_t domain = bench_settings().domain;
  if (kind == "shm" && !cellnet::ipc::ShmGateTransport::create_board(cell, 2)) {
    state.SkipWithError("no gate board");
    return;
  }
  const pid_t echo = start_echo(kind, cell, domain);
  auto transport = open_transport(kind, cell, 0, domain);
  GateUpdate update;
  // Until the echo is up: the first round trip may wait for discovery.
  bool up = transport != nullptr;
  for (int i = 0; up && i < 100; ++i) {
    transport->send(1, {0, 0});
    transport->flush();
    if (await(*transport, update)) break;
    up = i < 99;
  }
  if (!up) state.SkipWithError("the echo did not answer");
  LatencyRecorder recorder(state.max_iterations);
  std::uint32_t value = 1;
  for (auto _ : state) {
    if (!up) break;
    const auto start = Clock::now();
    transport->send(1, {0, value++});
    transport->flush();
    if (!await(*transport, update)) {
      state.SkipWithError("an update did not come back");
      break;
    }
    recorder.add((Clock::now() - start) / 2);
  }
  recorder.report(state);
  if (transport) {
    transport->send(1, {0, stop_value});
    for (int i = 0; i < 1000 && !transport->flush(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int status = 0;
  waitpid(echo, &status, 0);
  if (kind == "shm") cellnet::ipc::ShmGateTransport::remove_board(cell);
}

/// Bare Cyclone: topics `raw/CELL/ping` and `raw/CELL/pong`, the gate topics' QoS.
struct RawDds {
  dds_entity_t participant = 0;
  dds_entity_t writer = 0;
  dds_entity_t reader = 0;

  RawDds(const std::string& cell, std::uint32_t domain, bool pinger) {
    dds_create_domain(domain, cellnet::ipc::dds_loopback_config().c_str());
    participant = dds_create_participant(domain, nullptr, nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    const std::string out = "raw/" + cell + (pinger ? "/ping" : "/pong");
    const std::string in = "raw/" + cell + (pinger ? "/pong" : "/ping");
    writer = dds_create_writer(
        participant, dds_create_topic(participant, &cellnet_dds_GateMessage_desc, out.c_str(), nullptr, nullptr), qos,
        nullptr);
    reader = dds_create_reader(
        participant, dds_create_topic(participant, &cellnet_dds_GateMessage_desc, in.c_str(), nullptr, nullptr), qos,
        nullptr);
    dds_delete_qos(qos);
  }
  ~RawDds() { dds_delete(participant); }
  RawDds(const RawDds&) = delete;
  RawDds& operator=(const RawDds&) = delete;

  void write(std::uint32_t value) {
    const cellnet_dds_GateMessage message{0, value, 0, 0, 0};
    while (dds_write(writer, &message) < 0) {
    }
  }
  /// Busy-takes the next sample; false after `limit` without one.
  bool take(std::uint32_t& value, std::chrono::milliseconds limit) {
    cellnet_dds_GateMessage message{};
    void* samples[1] = {&message};
    dds_sample_info_t info{};
    const auto deadline = Clock::now() + limit;
    while (Clock::now() < deadline) {
      if (dds_take(reader, samples, &info, 1, 1) > 0 && info.valid_data) {
        value = message.value;
        return true;
      }
    }
    return false;
  }
};

int echo_raw(const std::string& cell, std::uint32_t domain) {
  RawDds dds(cell, domain, false);
  for (;;) {
    std::uint32_t value = 0;
    if (!dds.take(value, std::chrono::seconds(30))) return 1;
    if (value == stop_value) return 0;
    dds.write(value);
  }
}

void gate_message_raw(benchmark::State& state) {
  const std::string cell = "bench" + std::to_string(getpid()) + "raw";
  const std::uint32_t domain = bench_settings().domain;
  const pid_t echo = start_echo("dds_raw", cell, domain);
  RawDds dds(cell, domain, true);
  std::uint32_t value = 0;
  bool up = false;
  for (int i = 0; !up && i < 100; ++i) {
    dds.write(0);
    up = dds.take(value, std::chrono::milliseconds(100));
  }
  if (!up) state.SkipWithError("the echo did not answer");
  std::uint32_t sent = 0;
  while (up && dds.take(value, std::chrono::milliseconds(200))) {
  }  // the warm-up's late echoes
  LatencyRecorder recorder(state.max_iterations);
  for (auto _ : state) {
    if (!up) break;
    const auto start = Clock::now();
    dds.write(++sent);
    if (!dds.take(value, std::chrono::seconds(10))) {
      state.SkipWithError("a sample did not come back");
      break;
    }
    recorder.add((Clock::now() - start) / 2);
  }
  recorder.report(state);
  dds.write(stop_value);
  int status = 0;
  waitpid(echo, &status, 0);
}

}  // namespace

BENCHMARK_CAPTURE(gate_message, shm, std::string("shm"))
    ->Name("BM_GateMessage/shm")
    ->Iterations(round_trips)
    ->UseRealTime();
BENCHMARK_CAPTURE(gate_message, dds, std::string("dds"))
    ->Name("BM_GateMessage/dds")
    ->Iterations(round_trips)
    ->UseRealTime();
BENCHMARK(gate_message_raw)->Name("BM_GateMessage/dds_raw")->Iterations(round_trips)->UseRealTime();

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--gate-echo") {
    const std::string kind = argv[2];
    const std::string cell = argv[3];
    const auto domain = static_cast<std::uint32_t>(std::stoul(argv[4]));
    if (kind == "dds_raw") return echo_raw(cell, domain);
    auto transport = open_transport(kind, cell, 1, domain);
    return transport ? echo_transport(*transport) : 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
