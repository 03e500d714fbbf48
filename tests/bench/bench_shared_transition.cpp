// SPDX-License-Identifier: Apache-2.0
// A shared transition of a split cell carried out between two controllers' processes (issue 15, paper Fig. 10,
// 11): the time from the whole net's transition `meet` becoming enabled (left's `a_ready` marked, right ready) to
// it having fired in every controller (left's commit `meet`, right's `meet/take_right`):
//
//   BM_SharedTransition/shm: the gate messages through ShmGateTransport;
//   BM_SharedTransition/dds: through DdsGateTransport (Cyclone DDS, loopback-only configuration).
//
// Each side is the split cell's own engine and GateExchange on its part of the net (plan_split), run as the
// supervisor's cycle does (apply, fire, publish) without devices, busy-polling. The right side is this binary
// again (`--meet-right KIND CELL DOMAIN`); it stamps its firing's time (CLOCK_MONOTONIC, one clock for both
// processes) into a small shared-memory page the left side reads. Counters p50_ns and p99_ns.

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/ipc/dds_gate_transport.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "latency_recorder.hpp"
#include "spawn_self.hpp"
#include "split/gate_exchange.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using cellnet::runtime::detail::GateExchange;

constexpr std::int64_t handshakes = 1'000;
const std::vector<std::string> controllers{"left", "right"};

// `meet` is shared: left marks a_ready on `go`, right is ready at once after each meet.
constexpr const char* meet_net = R"(net: meet
places:
  - {id: a_wait, tokens: 1, controller: left}
  - {id: a_ready, controller: left}
  - {id: b_wait, tokens: 1, controller: right}
  - {id: b_ready, controller: right}
transitions:
  - {id: go, in: [a_wait], out: [a_ready], permissive: [go], controller: left}
  - {id: b_again, in: [b_wait], out: [b_ready], controller: right}
  - {id: meet, in: [a_ready, b_ready], out: [a_wait, b_wait]}
)";

/// What the right side tells the left: how many times it took its part of `meet`, and when it last did.
struct RightStamp {
  std::atomic<std::uint64_t> taken{0};
  std::atomic<std::int64_t> at_ns{0};
  std::atomic<bool> stop{false};
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

RightStamp* map_stamp(const std::string& cell, bool create) {
  const std::string name = "/" + cell + ".stamp";
  const int fd = shm_open(name.c_str(), O_RDWR | (create ? O_CREAT | O_TRUNC : 0), 0600);
  if (fd < 0) return nullptr;
  if (create && ftruncate(fd, sizeof(RightStamp)) != 0) {
    close(fd);
    return nullptr;
  }
  void* map = mmap(nullptr, sizeof(RightStamp), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (map == MAP_FAILED) return nullptr;
  return create ? new (map) RightStamp() : static_cast<RightStamp*>(map);
}

/// One controller: its part of the net, its engine and its gate exchange.
struct Controller {
  std::shared_ptr<const cellnet::net::CompiledNet> net;
  std::unique_ptr<cellnet::engine::Engine> engine;
  std::unique_ptr<GateExchange> gates;

  /// One supervisor cycle without devices; true when `watched` fired in it.
  bool cycle(cellnet::net::TransitionId watched) {
    gates->apply(*engine);
    bool fired = false;
    do {
      engine->run();
      for (const auto& e : engine->outbox()) {
        const auto* f = std::get_if<cellnet::engine::FiringEvent>(&e);
        fired = fired || (f != nullptr && f->transition == watched);
      }
      engine->clear_outbox();
    } while (engine->blocked_by_outbox());
    gates->publish(*engine);
    return fired;
  }
  [[nodiscard]] cellnet::net::TransitionId transition(const std::string& id) const {
    return static_cast<cellnet::net::TransitionId>(net->find_transition(id));
  }
  [[nodiscard]] bool marked(const std::string& place) const {
    return engine->marking()[static_cast<std::size_t>(net->find_place(place))] > 0;
  }
};

std::unique_ptr<Controller> open_controller(const std::string& kind, const std::string& cell, std::size_t me,
                                            std::uint32_t domain) {
  auto loaded = cellnet::net::load_net_text(meet_net, "meet.yaml");
  if (!loaded.ok()) return nullptr;
  cellnet::runtime::CellConfig config;
  config.cell = cell;
  const auto split = cellnet::runtime::plan_split(config, *loaded.net);
  if (!split.plan) return nullptr;
  std::unique_ptr<cellnet::ipc::GateTransport> transport;
  if (kind == "shm") {
    auto shm = cellnet::ipc::ShmGateTransport::open(cell, controllers, me);
    if (shm) transport = std::move(shm).value();
  } else {
    cellnet::ipc::DdsSettings settings;
    settings.domain = domain;
    auto dds = cellnet::ipc::DdsGateTransport::open(cell, controllers, me, settings, {});
    if (dds) transport = std::move(dds).value();
  }
  if (!transport) return nullptr;
  auto c = std::make_unique<Controller>();
  c->net = compile(split.plan->parts[me].net);
  c->engine = std::make_unique<cellnet::engine::Engine>(c->net);
  c->gates = std::make_unique<GateExchange>(*split.plan, me, *c->net, std::move(transport));
  return c;
}

/// The right side: cycles until told to stop (or 60 s without a handshake), stamping each take.
int run_right(const std::string& kind, const std::string& cell, std::uint32_t domain) {
  RightStamp* stamp = map_stamp(cell, false);
  auto right = open_controller(kind, cell, 1, domain);
  if (stamp == nullptr || !right) return 2;
  const auto take = right->transition("meet/take_right");
  auto idle_since = Clock::now();
  while (!stamp->stop.load(std::memory_order_acquire)) {
    if (right->cycle(take)) {
      stamp->at_ns.store(now_ns(), std::memory_order_relaxed);
      stamp->taken.fetch_add(1, std::memory_order_release);
      idle_since = Clock::now();
    }
    if (Clock::now() - idle_since > std::chrono::seconds(60)) return 1;
  }
  return 0;
}

pid_t start_right(const std::string& kind, const std::string& cell, std::uint32_t domain) {
  return spawn_self({"--meet-right", kind, cell, std::to_string(domain)});
}

/// Cycles left until the handshake of the last `meet` has come to rest on both sides (left's commit cleared,
/// right's acknowledgement and readiness reset and seen here), then 100 us more with nothing arriving.
bool settle(Controller& left, cellnet::net::TransitionId meet, std::chrono::seconds limit) {
  const auto deadline = Clock::now() + limit;
  auto quiet_since = Clock::now();
  while (Clock::now() < deadline) {
    const bool busy = left.gates->pending();
    left.cycle(meet);
    const bool rest = left.marked("a_wait") && !left.marked("meet/committed") && !left.marked("meet/ack_right") &&
                      !left.marked("meet/ready_right");
    if (busy || !rest) quiet_since = Clock::now();
    if (rest && Clock::now() - quiet_since > std::chrono::microseconds(100)) return true;
  }
  return false;
}

/// One handshake: `go` raised, until `meet` fired in left and right took its part. The time from `a_ready`
/// marked (the same cycle as `go`) to the later of the two firings; nullopt when it did not complete in time.
std::optional<std::int64_t> handshake(Controller& left, RightStamp& stamp, cellnet::net::SignalId go,
                                      cellnet::net::TransitionId meet, std::chrono::seconds limit) {
  const std::uint64_t taken = stamp.taken.load(std::memory_order_acquire);
  const std::int64_t enabled = now_ns();
  left.engine->set_signal(go, true);
  std::int64_t left_fired = 0;
  bool lowered = false;
  const auto deadline = Clock::now() + limit;
  while (left_fired == 0 || stamp.taken.load(std::memory_order_acquire) == taken) {
    if (Clock::now() > deadline) return std::nullopt;
    if (left.cycle(meet) && left_fired == 0) left_fired = now_ns();
    // `go` fired in the first cycle; lowered, so the next a_wait waits for the next handshake's.
    if (!lowered) lowered = left.engine->set_signal(go, false) || true;
  }
  return std::max(left_fired, stamp.at_ns.load(std::memory_order_relaxed)) - enabled;
}

void shared_transition(benchmark::State& state, const std::string& kind) {
  const std::string cell = "benchmeet" + std::to_string(getpid()) + kind;
  const auto domain = 1 + static_cast<std::uint32_t>(getpid() % 200);
  if (kind == "shm" && !cellnet::ipc::ShmGateTransport::create_board(cell, 2)) {
    state.SkipWithError("no gate board");
    return;
  }
  RightStamp* stamp = map_stamp(cell, true);
  const pid_t right = stamp != nullptr ? start_right(kind, cell, domain) : -1;
  auto left = open_controller(kind, cell, 0, domain);
  bool up = stamp != nullptr && right > 0 && left != nullptr;
  const auto go = up ? static_cast<cellnet::net::SignalId>(left->net->find_signal("go")) : 0;
  const auto meet = up ? left->transition("meet") : 0;
  // The first handshake waits for the right side to start (and, over DDS, for discovery): not timed.
  up = up && handshake(*left, *stamp, go, meet, std::chrono::seconds(60)).has_value();
  if (!up) state.SkipWithError("the first handshake did not complete");
  LatencyRecorder recorder(state.max_iterations);
  for (auto _ : state) {
    if (!up) break;
    state.PauseTiming();
    up = settle(*left, meet, std::chrono::seconds(10));
    state.ResumeTiming();
    const auto took = up ? handshake(*left, *stamp, go, meet, std::chrono::seconds(10)) : std::nullopt;
    if (!took) {
      state.SkipWithError("a handshake did not complete");
      break;
    }
    recorder.add(std::chrono::nanoseconds(*took));
  }
  recorder.report(state);
  if (stamp != nullptr) stamp->stop.store(true, std::memory_order_release);
  int status = 0;
  if (right > 0) waitpid(right, &status, 0);
  left.reset();
  if (stamp != nullptr) munmap(stamp, sizeof(RightStamp));
  shm_unlink(("/" + cell + ".stamp").c_str());
  if (kind == "shm") cellnet::ipc::ShmGateTransport::remove_board(cell);
}

}  // namespace

BENCHMARK_CAPTURE(shared_transition, shm, std::string("shm"))
    ->Name("BM_SharedTransition/shm")
    ->Iterations(handshakes)
    ->UseRealTime();
BENCHMARK_CAPTURE(shared_transition, dds, std::string("dds"))
    ->Name("BM_SharedTransition/dds")
    ->Iterations(handshakes)
    ->UseRealTime();

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--meet-right") {
    return run_right(argv[2], argv[3], static_cast<std::uint32_t>(std::stoul(argv[4])));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
