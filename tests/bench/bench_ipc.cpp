// SPDX-License-Identifier: Apache-2.0
// Round-trip latency and throughput of the cell's ring against other transports, two processes each,
// 64-byte messages, every variant busy-polling (no sleeping), all in one binary so one run compares them.
//
//   BM_PingPong/<transport>: parent sends, child echoes; counters p50_ns and p99_ns of the round trip.
//   BM_Throughput/<transport>: parent sends, child consumes; counter msgs_per_s.
//
// cellnet_ring carries a 64-byte payload (two 64-byte slots: header and payload do not fit one line);
// cellnet_ring_one_slot carries the 48 bytes that fit one slot with the header, the ring's best case.

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/interprocess/ipc/message_queue.hpp>
#include <chrono>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#ifdef CELLNET_BENCH_ICEORYX
#include <dirent.h>

#include <fstream>

#include "iceoryx_posh/popo/publisher.hpp"
#include "iceoryx_posh/popo/subscriber.hpp"
#include "iceoryx_posh/runtime/posh_runtime.hpp"
#endif

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "latency_recorder.hpp"

namespace {

namespace bip = boost::interprocess;
using cellnet::ipc::cpu_relax;
using Clock = std::chrono::steady_clock;

constexpr std::size_t message_size = 64;
constexpr std::int64_t ping_pong_iterations = 200'000;

/// Memory shared with the forked child: flags, counters.
struct SharedControl {
  alignas(64) std::atomic<std::uint64_t> stop{0};
  alignas(64) std::atomic<std::uint64_t> ready{0};
  alignas(64) std::atomic<std::uint64_t> consumed{0};
  alignas(64) std::atomic<std::uint64_t> bounce{0};  // atomic_floor's one cache line
};

SharedControl* make_shared_control() {
  void* memory =
      mmap(nullptr, sizeof(SharedControl), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  return new (memory) SharedControl();
}

void free_shared_control(SharedControl* control) {
  munmap(control, sizeof(SharedControl));
}

pid_t fork_child(const std::function<void()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    body();
    _exit(0);
  }
  return pid;
}

void wait_ready(const SharedControl& control) {
  while (control.ready.load(std::memory_order_acquire) == 0) {
    cpu_relax();
  }
}

void finish_child(SharedControl& control, pid_t child) {
  control.stop.store(1, std::memory_order_release);
  int status = 0;
  waitpid(child, &status, 0);
}

std::string bench_segment(const char* what) {
  return cellnet::ipc::segment_name("bench_" + std::string(what) + "_" + std::to_string(getpid()));
}

// ----------------------------------------------------------------------------------------------------
// ping-pong

template <std::size_t PayloadSize>
void ping_pong_cellnet_ring(benchmark::State& state) {
  using namespace cellnet::ipc;
  const std::string name = bench_segment("pingpong");
  auto created = CellSegment::create(SegmentOptions{name, "bench", 0600, false});
  if (!created.ok()) {
    state.SkipWithError(created.error().message.c_str());
    return;
  }
  CellSegment& segment = created.value();
  SharedControl* control = make_shared_control();
  const pid_t child = fork_child([&] {
    auto attached = CellSegment::attach(name);
    EndpointChannel& channel = attached->layout().endpoints[0];
    auto frame = std::make_unique<ReceivedFrame>();
    control->ready.store(1, std::memory_order_release);
    while (control->stop.load(std::memory_order_relaxed) == 0) {
      if (channel.to_device.try_pop(*frame) == PopStatus::OK) {
        while (channel.to_engine.try_push(frame->header.type, 1, frame->bytes()) != PushStatus::OK) {
          cpu_relax();
        }
      } else {
        cpu_relax();
      }
    }
  });
  EndpointChannel& channel = segment.layout().endpoints[0];
  auto frame = std::make_unique<ReceivedFrame>();
  std::byte payload[PayloadSize] = {};
  LatencyRecorder recorder(state.max_iterations);
  wait_ready(*control);
  auto before = Clock::now();
  for (auto _ : state) {
    while (channel.to_device.try_push(1, 1, payload) != PushStatus::OK) {
      cpu_relax();
    }
    while (channel.to_engine.try_pop(*frame) != PopStatus::OK) {
      cpu_relax();
    }
    const auto after = Clock::now();
    recorder.add(after - before);
    before = after;
  }
  finish_child(*control, child);
  free_shared_control(control);
  recorder.report(state);
}

void ping_pong_atomic_floor(benchmark::State& state) {
  SharedControl* control = make_shared_control();
  const pid_t child = fork_child([&] {
    control->ready.store(1, std::memory_order_release);
    std::uint64_t seen = 0;
    while (control->stop.load(std::memory_order_relaxed) == 0) {
      const std::uint64_t value = control->bounce.load(std::memory_order_acquire);
      if (value != seen && (value & 1U) != 0) {
        control->bounce.store(value + 1, std::memory_order_release);
        seen = value + 1;
      } else {
        cpu_relax();
      }
    }
  });
  LatencyRecorder recorder(state.max_iterations);
  wait_ready(*control);
  std::uint64_t value = 0;
  auto before = Clock::now();
  for (auto _ : state) {
    control->bounce.store(value + 1, std::memory_order_release);
    while (control->bounce.load(std::memory_order_acquire) != value + 2) {
      cpu_relax();
    }
    value += 2;
    const auto after = Clock::now();
    recorder.add(after - before);
    before = after;
  }
  finish_child(*control, child);
  free_shared_control(control);
  recorder.report(state);
}

void ping_pong_boost_message_queue(benchmark::State& state) {
  const std::string ping = "cellnet_bench_ping_" + std::to_string(getpid());
  const std::string pong = "cellnet_bench_pong_" + std::to_string(getpid());
  bip::message_queue::remove(ping.c_str());
  bip::message_queue::remove(pong.c_str());
  bip::message_queue to_child(bip::create_only, ping.c_str(), 256, message_size);
  bip::message_queue to_parent(bip::create_only, pong.c_str(), 256, message_size);
  SharedControl* control = make_shared_control();
  const pid_t child = fork_child([&] {
    bip::message_queue in(bip::open_only, ping.c_str());
    bip::message_queue out(bip::open_only, pong.c_str());
    char buffer[message_size];
    bip::message_queue::size_type received = 0;
    unsigned priority = 0;
    control->ready.store(1, std::memory_order_release);
    while (control->stop.load(std::memory_order_relaxed) == 0) {
      if (in.try_receive(buffer, sizeof buffer, received, priority)) {
        while (!out.try_send(buffer, received, 0)) {
          cpu_relax();
        }
      } else {
        cpu_relax();
      }
    }
  });
  char buffer[message_size] = {};
  bip::message_queue::size_type received = 0;
  unsigned priority = 0;
  LatencyRecorder recorder(state.max_iterations);
  wait_ready(*control);
  auto before = Clock::now();
  for (auto _ : state) {
    while (!to_child.try_send(buffer, sizeof buffer, 0)) {
      cpu_relax();
    }
    while (!to_parent.try_receive(buffer, sizeof buffer, received, priority)) {
      cpu_relax();
    }
    const auto after = Clock::now();
    recorder.add(after - before);
    before = after;
  }
  finish_child(*control, child);
  free_shared_control(control);
  bip::message_queue::remove(ping.c_str());
  bip::message_queue::remove(pong.c_str());
  recorder.report(state);
}

/// Reads or writes exactly size bytes on a non-blocking socket, busy polling.
template <class Io>
bool transfer_exactly(Io io, char* data, std::size_t size, const std::atomic<std::uint64_t>* stop) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = io(data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
      return false;
    } else if (stop != nullptr && stop->load(std::memory_order_relaxed) != 0) {
      return false;
    } else {
      cpu_relax();
    }
  }
  return true;
}

void ping_pong_unix_socket(benchmark::State& state) {
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, fds) != 0) {
    state.SkipWithError("socketpair failed");
    return;
  }
  SharedControl* control = make_shared_control();
  const pid_t child = fork_child([&] {
    close(fds[0]);
    const int fd = fds[1];
    char buffer[message_size];
    control->ready.store(1, std::memory_order_release);
    const auto receive = [fd](char* data, std::size_t size) { return recv(fd, data, size, MSG_DONTWAIT); };
    const auto send_all = [fd](char* data, std::size_t size) { return send(fd, data, size, MSG_DONTWAIT); };
    while (transfer_exactly(receive, buffer, sizeof buffer, &control->stop) &&
           transfer_exactly(send_all, buffer, sizeof buffer, &control->stop)) {
    }
  });
  close(fds[1]);
  const int fd = fds[0];
  const auto receive = [fd](char* data, std::size_t size) { return recv(fd, data, size, MSG_DONTWAIT); };
  const auto send_all = [fd](char* data, std::size_t size) { return send(fd, data, size, MSG_DONTWAIT); };
  char buffer[message_size] = {};
  LatencyRecorder recorder(state.max_iterations);
  wait_ready(*control);
  auto before = Clock::now();
  for (auto _ : state) {
    if (!transfer_exactly(send_all, buffer, sizeof buffer, nullptr) ||
        !transfer_exactly(receive, buffer, sizeof buffer, nullptr)) {
      state.SkipWithError("socket transfer failed");
      break;
    }
    const auto after = Clock::now();
    recorder.add(after - before);
    before = after;
  }
  close(fd);
  finish_child(*control, child);
  free_shared_control(control);
  recorder.report(state);
}

// ----------------------------------------------------------------------------------------------------
// throughput

/// Runs the loop, then waits for the consumer to have everything; msgs_per_s over that whole time.
template <class Send>
void measure_throughput(benchmark::State& state, SharedControl& control, Send&& send_one) {
  wait_ready(control);
  std::uint64_t sent = 0;
  const auto start = Clock::now();
  for (auto _ : state) {
    send_one(sent);
    ++sent;
  }
  while (control.consumed.load(std::memory_order_acquire) < sent) {
    cpu_relax();
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  state.counters["msgs_per_s"] = static_cast<double>(sent) / seconds;
}

void throughput_cellnet_ring(benchmark::State& state) {
  using namespace cellnet::ipc;
  const std::string name = bench_segment("throughput");
  auto created = CellSegment::create(SegmentOptions{name, "bench", 0600, false});
  if (!created.ok()) {
    state.SkipWithError(created.error().message.c_str());
    return;
  }
  EndpointRing& ring = created->layout().endpoints[0].to_engine;
  SharedControl* control = make_shared_control();
  const pid_t child = fork_child([&] {
    auto attached = CellSegment::attach(name);
    EndpointRing& in = attached->layout().endpoints[0].to_engine;
    auto frame = std::make_unique<ReceivedFrame>();
    std::uint64_t consumed = 0;
    control->ready.store(1, std::memory_order_release);
    while (control->stop.load(std::memory_order_relaxed) == 0) {
      if (in.try_pop(*frame) == PopStatus::OK) {
        control->consumed.store(++consumed, std::memory_order_release);
      } else {
        cpu_relax();
      }
    }
  });
  std::byte payload[message_size] = {};
  measure_throughput(state, *control, [&](std::uint64_t n) {
    std::memcpy(payload, &n, sizeof n);
    while (ring.try_push(1, 1, payload) != PushStatus::OK) {
      cpu_relax();
    }
  });
  finish_child(*control, child);
  free_shared_control(control);
}

void throughput_boost_message_queue(benchmark::State& state) {
  const std::string queue_name = "cellnet_bench_tp_" + std::to_string(getpid());
  bip::message_queue::remove(queue_name.c_str());
  bip::message_queue queue(bip::create_only, queue_name.c_str(), 256, message_size);
  SharedControl* control = make_shared_control();
  const pid_t child = fork_child([&] {
    bip::message_queue in(bip::open_only, queue_name.c_str());
    char buffer[message_size];
    bip::message_queue::size_type received = 0;
    unsigned priority = 0;
    std::uint64_t consumed = 0;
    control->ready.store(1, std::memory_order_release);
    while (control->stop.load(std::memory_order_relaxed) == 0) {
      if (in.try_receive(buffer, sizeof buffer, received, priority)) {
        control->consumed.store(++consumed, std::memory_order_release);
      } else {
        cpu_relax();
      }
    }
  });
  char buffer[message_size] = {};
  measure_throughput(state, *control, [&](std::uint64_t n) {
    std::memcpy(buffer, &n, sizeof n);
    while (!queue.try_send(buffer, sizeof buffer, 0)) {
      cpu_relax();
    }
  });
  finish_child(*control, child);
  free_shared_control(control);
  bip::message_queue::remove(queue_name.c_str());
}

#ifdef CELLNET_BENCH_ICEORYX
// iceoryx needs its RouDi daemon (global to the machine: tools/bench.sh starts one if none runs) and one
// runtime per process, so its echo side is this binary exec'ed again with --iceoryx-echo, not a plain fork.

struct IceoryxMessage {
  std::byte bytes[message_size];
};
constexpr std::byte iceoryx_stop_marker{0xFF};

bool roudi_running() {
  DIR* proc = opendir("/proc");
  if (proc == nullptr) {
    return false;
  }
  bool found = false;
  while (const dirent* entry = readdir(proc)) {
    if (entry->d_name[0] < '0' || entry->d_name[0] > '9') {
      continue;
    }
    std::ifstream comm(std::string("/proc/") + entry->d_name + "/comm");
    std::string command;
    if (std::getline(comm, command) && command == "iox-roudi") {
      found = true;
      break;
    }
  }
  closedir(proc);
  return found;
}

void init_iceoryx_runtime(const std::string& name) {
  iox::runtime::PoshRuntime::initRuntime(iox::RuntimeName_t(iox::cxx::TruncateToCapacity, name.c_str()));
}

iox::capro::ServiceDescription iceoryx_service(const char* direction, const std::string& suffix) {
  return {iox::capro::IdString_t(iox::cxx::TruncateToCapacity, "cellnet_bench"),
          iox::capro::IdString_t(iox::cxx::TruncateToCapacity, direction),
          iox::capro::IdString_t(iox::cxx::TruncateToCapacity, suffix.c_str())};
}

int iceoryx_echo(const std::string& suffix) {
  init_iceoryx_runtime("cellnet-bench-echo-" + std::to_string(getpid()));
  iox::popo::SubscriberOptions options;
  options.queueCapacity = 16;
  iox::popo::Subscriber<IceoryxMessage> ping(iceoryx_service("ping", suffix), options);
  iox::popo::Publisher<IceoryxMessage> pong(iceoryx_service("pong", suffix));
  for (;;) {
    auto taken = ping.take();
    if (taken.has_error()) {
      cpu_relax();
      continue;
    }
    const IceoryxMessage& in = *taken.value();
    if (in.bytes[0] == iceoryx_stop_marker) {
      return 0;
    }
    auto loaned = pong.loan();
    while (loaned.has_error()) {
      cpu_relax();
      loaned = pong.loan();
    }
    std::memcpy(loaned.value().get(), &in, sizeof in);
    loaned.value().publish();
  }
}

void ping_pong_iceoryx(benchmark::State& state) {
  if (!roudi_running()) {
    state.SkipWithError("iox-roudi is not running (tools/bench.sh starts one)");
    return;
  }
  static bool runtime_ready = false;
  if (!runtime_ready) {
    init_iceoryx_runtime("cellnet-bench-" + std::to_string(getpid()));
    runtime_ready = true;
  }
  static int run = 0;
  const std::string suffix = std::to_string(getpid()) + "_" + std::to_string(run++);
  iox::popo::Publisher<IceoryxMessage> ping(iceoryx_service("ping", suffix));
  iox::popo::SubscriberOptions options;
  options.queueCapacity = 16;
  iox::popo::Subscriber<IceoryxMessage> pong(iceoryx_service("pong", suffix), options);
  const pid_t child = fork();
  if (child == 0) {
    execl("/proc/self/exe", "bench_ipc", "--iceoryx-echo", suffix.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto connect_deadline = Clock::now() + std::chrono::seconds(20);
  while ((!ping.hasSubscribers() || pong.getSubscriptionState() != iox::SubscribeState::SUBSCRIBED) &&
         Clock::now() < connect_deadline) {
    usleep(1000);
  }
  const auto send = [&](std::byte first) {
    auto loaned = ping.loan();
    while (loaned.has_error()) {
      cpu_relax();
      loaned = ping.loan();
    }
    std::memset(loaned.value().get(), 0, sizeof(IceoryxMessage));
    loaned.value().get()->bytes[0] = first;
    loaned.value().publish();
  };
  if (!ping.hasSubscribers()) {
    state.SkipWithError("the iceoryx echo process did not connect");
  } else {
    LatencyRecorder recorder(state.max_iterations);
    auto before = Clock::now();
    for (auto _ : state) {
      send(std::byte{1});
      for (;;) {
        auto taken = pong.take();
        if (!taken.has_error()) {
          break;
        }
        cpu_relax();
      }
      const auto after = Clock::now();
      recorder.add(after - before);
      before = after;
    }
    recorder.report(state);
  }
  send(iceoryx_stop_marker);
  int status = 0;
  waitpid(child, &status, 0);
}
#endif

}  // namespace

BENCHMARK(ping_pong_cellnet_ring<64>)
    ->Name("BM_PingPong/cellnet_ring")
    ->Iterations(ping_pong_iterations)
    ->UseRealTime();
BENCHMARK(ping_pong_cellnet_ring<48>)
    ->Name("BM_PingPong/cellnet_ring_one_slot")
    ->Iterations(ping_pong_iterations)
    ->UseRealTime();
BENCHMARK(ping_pong_boost_message_queue)
    ->Name("BM_PingPong/boost_message_queue")
    ->Iterations(ping_pong_iterations)
    ->UseRealTime();
#ifdef CELLNET_BENCH_ICEORYX
BENCHMARK(ping_pong_iceoryx)->Name("BM_PingPong/iceoryx")->Iterations(ping_pong_iterations)->UseRealTime();
#endif
BENCHMARK(ping_pong_unix_socket)
    ->Name("BM_PingPong/unix_socket")
    ->Iterations(ping_pong_iterations)
    ->UseRealTime();
BENCHMARK(ping_pong_atomic_floor)
    ->Name("BM_PingPong/atomic_floor")
    ->Iterations(ping_pong_iterations)
    ->UseRealTime();
BENCHMARK(throughput_cellnet_ring)->Name("BM_Throughput/cellnet_ring")->Iterations(20'000'000)->UseRealTime();
BENCHMARK(throughput_boost_message_queue)
    ->Name("BM_Throughput/boost_message_queue")
    ->Iterations(2'000'000)
    ->UseRealTime();

int main(int argc, char** argv) {
#ifdef CELLNET_BENCH_ICEORYX
  if (argc == 3 && std::string(argv[1]) == "--iceoryx-echo") {
    return iceoryx_echo(argv[2]);
  }
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
