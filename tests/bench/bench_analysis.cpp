// State-space exploration speed on the performance tier of ../shared/mcc (issue 3): BM_StateSpace is the
// explorer `cellnet analyze` uses (counting only), BM_StateSpaceBaseline the plain search it is measured against.
// Both are single-threaded and their rates are per CPU second: the machine is shared, and wall time there
// measures the neighbours' builds as much as the search. BM_StateSpaceThreads/<model>/<N> is the explorer
// with N threads (`--threads N`) per wall second, with N = 1 beside it as its own reference.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/analysis/state_space.hpp"

#include "baseline_search.hpp"

namespace {

const char* const MODELS[] = {"Dekker-PT-015", "SharedMemory-PT-000010", "Railroad-PT-010", "Peterson-PT-3",
                              "ResAllocation-PT-R020C002"};

std::string mcc_dir() {
  if (const char* env = std::getenv("CELLNET_MCC_DIR")) return env;
  return std::string(CELLNET_SOURCE_DIR) + "/../shared/mcc";
}

std::shared_ptr<const cellnet::net::CompiledNet> load(const std::string& model) {
  auto loaded = cellnet::net::load_net(mcc_dir() + "/models/" + model + ".pnml");
  if (!loaded.ok()) return nullptr;
  return cellnet::net::compile(*loaded.net, cellnet::net::Semantics::PT);
}

void set_counters(benchmark::State& state, std::uint64_t states, std::uint64_t edges, double bytes) {
  state.counters["states"] = static_cast<double>(states);
  state.counters["states_per_s"] =
      benchmark::Counter(static_cast<double>(states), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["edges_per_s"] =
      benchmark::Counter(static_cast<double>(edges), benchmark::Counter::kIsIterationInvariantRate);
  if (bytes > 0) state.counters["bytes_per_state"] = bytes / static_cast<double>(states);
}

void state_space_with(benchmark::State& state, const std::string& model, unsigned threads) {
  auto net = load(model);
  if (!net) {
    state.SkipWithError(("model not found under " + mcc_dir()).c_str());
    return;
  }
  std::uint64_t states = 0;
  std::uint64_t edges = 0;
  std::size_t bytes = 0;
  cellnet::analysis::ExploreOptions options;
  options.threads = threads;
  for (auto _ : state) {
    auto space = cellnet::analysis::StateSpace::explore(*net, options);
    states = space.state_count();
    edges = space.edge_count();
    bytes = space.store_bytes();
    benchmark::DoNotOptimize(states);
  }
  set_counters(state, states, edges, static_cast<double>(bytes));
  state.counters["places"] = static_cast<double>(net->place_count());
  state.counters["bytes_goal"] = static_cast<double>((net->place_count() + 7) / 8 + 16);
}

void state_space(benchmark::State& state, const std::string& model) { state_space_with(state, model, 1); }

void state_space_threads(benchmark::State& state, const std::string& model) {
  state_space_with(state, model, static_cast<unsigned>(state.range(0)));
}

void baseline(benchmark::State& state, const std::string& model) {
  auto net = load(model);
  if (!net) {
    state.SkipWithError(("model not found under " + mcc_dir()).c_str());
    return;
  }
  std::pair<std::uint64_t, std::uint64_t> result;
  for (auto _ : state) {
    result = cellnet::bench::explore_baseline(*net);
    benchmark::DoNotOptimize(result);
  }
  set_counters(state, result.first, result.second, 0);
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* model : MODELS) {
    benchmark::RegisterBenchmark((std::string("BM_StateSpace/") + model).c_str(), state_space, std::string(model))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark((std::string("BM_StateSpaceBaseline/") + model).c_str(), baseline,
                                 std::string(model))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark((std::string("BM_StateSpaceThreads/") + model).c_str(), state_space_threads,
                                 std::string(model))
        ->Arg(1)
        ->Arg(2)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
