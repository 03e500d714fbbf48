// SPDX-License-Identifier: Apache-2.0
// BM_WebEventToClient (issue 16): the time from a firing in a running cell to its WebSocket frame reaching a
// client of `cellnet web`, beside the trace ring's own latency in the same run (a `cellnet trace --json`
// reading the same cell: firing to its decoded line).
//
// A real cell (`cellnet run`, two scripted devices passing a token every few milliseconds), a real `cellnet
// web` and `cellnet trace` beside it, all processes of the build tree. Each firing's `time_ns` is the cell's
// monotonic stamp; a reader stamps it again (CLOCK_MONOTONIC, the same clock) when its frame or line arrives.
// Counters: p50_ns, p99_ns (web), trace_p50_ns, trace_p99_ns, firings. The web figure includes the feed's
// frame period (events are coalesced per 50 ms), which is what a viewer sees.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <utility>  // Boost 1.74's Asio needs <utility> before it with g++ 12 in C++20.
#include <vector>

#include "cellnet/ipc/wait_policy.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t firings_wanted = 400;
constexpr auto limit = std::chrono::seconds(120);  // every wait is bounded
/// Firings are counted from this long after the client connected: what came before (the start, the catch-up
/// of a tracer that began at the cell's first event) is not latency.
constexpr std::uint64_t settle_ns = 500'000'000;

/// monotonic_ns() from which firings count; 0 until the WebSocket client is connected.
std::atomic<std::uint64_t> measure_from{0};

/// A child process of the build tree's cellnet, its stdout on a pipe.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& dir) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, STDERR_FILENO);
      close(out[0]);
      if (chdir(dir.c_str()) != 0) _exit(127);
      std::vector<char*> argv;
      std::string program = CELLNET_BINARY_DIR "/bin/cellnet";
      argv.push_back(program.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(program.c_str(), argv.data());
      _exit(127);
    }
    close(out[1]);
    out_ = fdopen(out[0], "r");
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGINT);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    if (out_ != nullptr) fclose(out_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  /// The next line of its stdout, false at its end.
  bool line(std::string& text) {
    char* buffer = nullptr;
    std::size_t size = 0;
    const ssize_t n = out_ == nullptr ? -1 : getline(&buffer, &size, out_);
    if (n >= 0) text.assign(buffer, static_cast<std::size_t>(n));
    free(buffer);
    return n >= 0;
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
};

/// A cell of two scripted devices passing one token: a firing every few milliseconds.
fs::path write_cell(const std::string& cell) {
  const fs::path dir = fs::temp_directory_path() / ("cellnet-bench-web-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "net.yaml") << "net: bench_web\n"
                                     "places:\n"
                                     "  - id: a\n    tokens: 1\n    action: {device: left, command: MOVE}\n"
                                     "  - id: b\n    action: {device: right, command: MOVE}\n"
                                     "transitions:\n"
                                     "  - {id: to_b, in: [a], out: [b]}\n"
                                     "  - {id: to_a, in: [b], out: [a]}\n";
  std::ofstream(dir / "cell.yaml") << "cell: " << cell << "\nnet: net.yaml\nplugin_dirs: [" CELLNET_BINARY_DIR
                                   << "/lib]\ndevices:\n"
                                      "  - {name: left, plugin: scripted, params: {duration: 0.004}}\n"
                                      "  - {name: right, plugin: scripted, params: {duration: 0.004}}\n";
  return dir;
}

bool cell_up(const std::string& cell, const fs::path& dir) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  const std::string command =
      "cd '" + dir.string() + "' && " CELLNET_BINARY_DIR "/bin/cellnet status " + cell + " >/dev/null 2>&1";
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::system(command.c_str()) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

std::uint64_t since(std::uint64_t stamp_ns) {
  const std::uint64_t now = cellnet::ipc::monotonic_ns();
  return now > stamp_ns ? now - stamp_ns : 0;
}

/// Firing latencies seen by `cellnet trace --json`, until `stop`.
void read_trace(Child& trace, std::vector<std::uint64_t>& out, const std::atomic<bool>& stop) {
  std::string line;
  while (!stop.load() && out.size() < 100 * firings_wanted && trace.line(line)) {
    const json e = json::parse(line, nullptr, false);
    const std::uint64_t from = measure_from.load();
    if (e.is_discarded() || e.value("type", "") != "fire" || from == 0) continue;
    if (const std::uint64_t stamp = e.value("time_ns", 0ULL); stamp >= from) out.push_back(since(stamp));
  }
}

/// Firing latencies seen by a WebSocket client of `cellnet web` at `port`.
std::vector<std::uint64_t> read_web(std::uint16_t port) {
  namespace beast = boost::beast;
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket socket(io);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  beast::websocket::stream<boost::asio::ip::tcp::socket> ws(std::move(socket));
  const std::string host = "127.0.0.1:" + std::to_string(port);
  ws.set_option(beast::websocket::stream_base::decorator([&](beast::websocket::request_type& request) {
    request.set(beast::http::field::origin, "http://" + host);
  }));
  ws.handshake(host, "/ws");
  measure_from.store(cellnet::ipc::monotonic_ns() + settle_ns);
  std::vector<std::uint64_t> out;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  beast::flat_buffer buffer;
  while (out.size() < firings_wanted && std::chrono::steady_clock::now() < deadline) {
    ws.read(buffer);
    const std::uint64_t arrived = cellnet::ipc::monotonic_ns();
    const json frame = json::parse(beast::buffers_to_string(buffer.data()), nullptr, false);
    buffer.consume(buffer.size());
    if (frame.is_discarded() || frame.value("type", "") != "events") continue;
    for (const auto& e : frame["events"]) {
      const auto stamp = e.value("time_ns", 0ULL);
      if (e.value("type", "") == "fire" && stamp >= measure_from.load() && stamp < arrived) {
        out.push_back(arrived - stamp);
      }
    }
  }
  ws.close(beast::websocket::close_code::normal);
  return out;
}

double percentile(std::vector<std::uint64_t> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]);
}

void web_event_to_client(benchmark::State& state) {
  const std::string cell = "benchweb" + std::to_string(getpid());
  const fs::path dir = write_cell(cell);
  for (auto _ : state) {
    measure_from.store(0);
    Child run({"run", "cell.yaml"}, dir);
    if (!cell_up(cell, dir)) {
      state.SkipWithError("the cell did not come up");
      return;
    }
    Child web({"web", cell, "--port", "0"}, dir);
    std::string line;
    std::smatch m;
    const std::regex url(R"(at http://127\.0\.0\.1:(\d+)/)");
    if (!web.line(line) || !std::regex_search(line, m, url)) {
      state.SkipWithError("cellnet web printed no URL");
      return;
    }
    Child trace({"trace", cell, "--json"}, dir);
    std::vector<std::uint64_t> traced;
    std::atomic<bool> stop{false};
    std::thread tracer([&] { read_trace(trace, traced, stop); });
    const auto seen = read_web(static_cast<std::uint16_t>(std::stoi(m[1].str())));
    stop.store(true);
    const std::string stop_cell =
        "cd '" + dir.string() + "' && " CELLNET_BINARY_DIR "/bin/cellnet stop " + cell + " >/dev/null 2>&1";
    if (std::system(stop_cell.c_str()) != 0) state.SkipWithError("the cell did not stop");
    tracer.join();  // the tracer ends with the cell
    state.SetIterationTime(percentile(seen, 0.5) * 1e-9);
    state.counters["p50_ns"] = percentile(seen, 0.5);
    state.counters["p99_ns"] = percentile(seen, 0.99);
    state.counters["trace_p50_ns"] = percentile(traced, 0.5);
    state.counters["trace_p99_ns"] = percentile(traced, 0.99);
    state.counters["firings"] = static_cast<double>(seen.size());
  }
  fs::remove_all(dir);
}

}  // namespace

BENCHMARK(web_event_to_client)
    ->Name("BM_WebEventToClient")
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
