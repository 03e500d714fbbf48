// SPDX-License-Identifier: Apache-2.0
// State-space exploration speed on the performance tier of ../shared/mcc (issue 3): BM_StateSpace is the
// explorer `cellnet analyze` uses (counting only), BM_StateSpaceBaseline the plain search it is measured against.
// Both are single-threaded and their rates are per CPU second: the machine is shared, and wall time there
// measures the neighbours' builds as much as the search. BM_StateSpaceThreads/<model>/<N> is the explorer
// with N threads (`--threads N`) per wall second, with N = 1 beside it as its own reference.
// BM_Deadlock/<model>/{full,por,por_reduce} is `analyze --only deadlock` with `--por off --reduce off`, with the
// stubborn sets alone (`--reduce off`), and with the structural reduction before them (the default; issue 18):
// CPU time to the answer and states stored. BM_Formulas/<model> decides all 48 contest formulas of the model
// in one search (the upper bounds need every marking, so no reduction applies), total CPU time.
// BM_Deadlock also runs on three contest instances too big to enumerate (TOO_BIG), generated into the build
// tree (tests/support/mcc_families.hpp); their `full` variant stops at 2 GiB or 120 s with `partial` 1. And on
// models where the later rules matter (NEW_RULES): TokenRing-PT-015, which only the deadlock proof answers in
// time (its searches stop at the same limits), and two that pre-agglomeration reduces.
// BM_BlockHandover/{one_thread,two_threads} is what BM_StateSpaceThreads pays to share work: a 512 KiB block
// (a block's successors) written and then read by one thread, or written by a second thread and read by the
// first, in turns; counter ns_per_line, per 64-byte line.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/analysis/analysis.hpp"
#include "cellnet/analysis/contest_formulas.hpp"
#include "cellnet/analysis/state_space.hpp"
#include "cellnet/net/io/mcc_formula_reader.hpp"

#include "baseline_search.hpp"
#include "mcc_families.hpp"

namespace {

const char* const MODELS[] = {"Dekker-PT-015", "SharedMemory-PT-000010", "Railroad-PT-010", "Peterson-PT-3",
                              "ResAllocation-PT-R020C002"};

/// Contest instances whose full state space does not fit this machine (README, "Contest models too big to
/// enumerate"): built by the family generator, not read from ../shared/mcc.
const char* const TOO_BIG[] = {"ResAllocation-PT-R050C002", "ResAllocation-PT-R100C002", "SharedMemory-PT-000100"};

/// Models of ../shared/mcc where pre-agglomeration or the deadlock proof matters.
const char* const NEW_RULES[] = {"TokenRing-PT-015", "Anderson-PT-04", "EisenbergMcGuire-PT-03"};

std::string mcc_dir() {
  if (const char* env = std::getenv("CELLNET_MCC_DIR")) return env;
  return std::string(CELLNET_SOURCE_DIR) + "/../shared/mcc";
}

/// A model of ../shared/mcc, or one of TOO_BIG generated into the build tree.
std::shared_ptr<const cellnet::net::CompiledNet> load(const std::string& model) {
  std::string file = mcc_dir() + "/models/" + model + ".pnml";
  if (std::find(std::begin(TOO_BIG), std::end(TOO_BIG), model) != std::end(TOO_BIG)) {
    file = cellnet::test::write_mcc_instance(*cellnet::test::parse_mcc_instance(model),
                                             std::filesystem::path(CELLNET_BINARY_DIR) / "bench" / "mcc_generated");
  }
  auto loaded = cellnet::net::load_net(file);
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

/// `analyze --only deadlock`, with the stubborn sets when `por` and the structural reduction when `reduce`.
void deadlock(benchmark::State& state, const std::string& model, bool por, bool reduce) {
  auto net = load(model);
  if (!net) {
    state.SkipWithError(("model not found under " + mcc_dir()).c_str());
    return;
  }
  cellnet::analysis::AnalysisOptions options;
  options.questions = cellnet::analysis::question::DEADLOCK;
  options.max_states = 0;
  options.partial_order = por;
  options.structural = reduce;
  const bool too_big = std::find(std::begin(TOO_BIG), std::end(TOO_BIG), model) != std::end(TOO_BIG) ||
                       model == "TokenRing-PT-015";
  if (too_big) options.max_memory = std::size_t{2} << 30;
  cellnet::analysis::AnalysisReport report;
  for (auto _ : state) {
    if (too_big) options.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    report = cellnet::analysis::analyze(*net, options);
    benchmark::DoNotOptimize(report.states);
  }
  state.counters["states"] = static_cast<double>(report.states);
  state.counters["deadlock"] = report.deadlock.value_or(false) ? 1 : 0;
  state.counters["decided"] = report.deadlock.has_value() ? 1 : 0;  // 0: stopped at a limit, partial
  state.counters["partial"] = report.partial && report.partial_reason != cellnet::analysis::StopReason::ANSWERED ? 1 : 0;
  state.counters["reduced"] = report.reductions.empty() ? 0 : 1;
  state.counters["removed_places"] = report.removed ? static_cast<double>(report.removed->places.size()) : 0;
  state.counters["pre_agglomerated"] =
      report.removed ? static_cast<double>(report.removed->pre_agglomerated.size()) : 0;
  const auto& used = report.reductions;
  state.counters["proved"] = std::find(used.begin(), used.end(), "deadlock-proof") != used.end() ? 1 : 0;
}

/// All three formula files of a model decided in one search.
void formulas(benchmark::State& state, const std::string& model) {
  auto net = load(model);
  if (!net) {
    state.SkipWithError(("model not found under " + mcc_dir()).c_str());
    return;
  }
  std::vector<cellnet::net::ContestFormula> all;
  cellnet::base::Diagnostics problems;
  for (const char* category : {"ReachabilityCardinality", "ReachabilityFireability", "UpperBounds"}) {
    auto read = cellnet::net::read_contest_formulas_file(mcc_dir() + "/formulas/" + model + "/" + category + ".xml");
    problems.append(read.diagnostics);
    if (read.ok() && cellnet::net::bind_contest_formulas(read.formulas, *net, problems)) {
      all.insert(all.end(), read.formulas.begin(), read.formulas.end());
    }
  }
  if (!problems.ok()) {
    state.SkipWithError(problems.to_string().c_str());
    return;
  }
  cellnet::analysis::AnalysisOptions options;
  options.questions = 0;
  options.max_states = 0;
  cellnet::analysis::ask_formulas(all, options);
  std::size_t decided = 0;
  std::uint64_t states = 0;
  for (auto _ : state) {
    const auto report = cellnet::analysis::analyze(*net, options);
    const auto answers = cellnet::analysis::formula_answers(all, report);
    decided = static_cast<std::size_t>(
        std::count_if(answers.begin(), answers.end(), [](const auto& a) { return a.answer.has_value(); }));
    states = report.states;
  }
  state.counters["formulas"] = static_cast<double>(all.size());
  state.counters["decided"] = static_cast<double>(decided);
  state.counters["states"] = static_cast<double>(states);
}

/// BM_BlockHandover: `handed` false, one thread writes the block and reads it back; true, a second thread
/// writes it and this one reads it, taking turns through one atomic.
void block_handover(benchmark::State& state, bool handed) {
  constexpr std::size_t WORDS = 512 * 1024 / sizeof(std::uint64_t);
  std::vector<std::uint64_t> block(WORDS);
  std::atomic<std::uint64_t> turn{0};  // odd: the block is written and may be read; even: it may be written
  std::atomic<bool> stop{false};
  const auto write = [&block](std::uint64_t round) {
    for (std::size_t i = 0; i < WORDS; ++i) block[i] = i + round;
  };
  std::thread writer;
  if (handed) {
    writer = std::thread([&] {
      for (std::uint64_t round = 0;; ++round) {
        while (turn.load(std::memory_order_acquire) != 2 * round) {
          if (stop.load(std::memory_order_relaxed)) return;
          std::this_thread::yield();
        }
        write(round);
        turn.store(2 * round + 1, std::memory_order_release);
      }
    });
  }
  std::uint64_t sum = 0;
  std::uint64_t round = 0;
  const auto began = std::chrono::steady_clock::now();
  for (auto _ : state) {
    if (handed) {
      while (turn.load(std::memory_order_acquire) != 2 * round + 1) std::this_thread::yield();
    } else {
      write(round);
    }
    for (std::size_t i = 0; i < WORDS; ++i) sum += block[i];
    ++round;
    if (handed) turn.store(2 * round, std::memory_order_release);
  }
  const std::chrono::duration<double, std::nano> spent = std::chrono::steady_clock::now() - began;
  benchmark::DoNotOptimize(sum);
  if (handed) {
    stop.store(true);
    writer.join();
  }
  const double lines = static_cast<double>(state.iterations()) * WORDS * sizeof(std::uint64_t) / 64;
  state.counters["ns_per_line"] = spent.count() / lines;
}

/// BM_Deadlock's variants: suffix -> (stubborn sets, structural reduction).
const std::pair<const char*, std::pair<bool, bool>> DEADLOCK_VARIANTS[] = {
    {"/full", {false, false}}, {"/por", {true, false}}, {"/por_reduce", {true, true}}};

/// BM_Deadlock/<model>/{full,por,por_reduce}.
void register_deadlock(const char* model) {
  for (const auto& [suffix, por_reduce] : DEADLOCK_VARIANTS) {
    benchmark::RegisterBenchmark((std::string("BM_Deadlock/") + model + suffix).c_str(), deadlock,
                                 std::string(model), por_reduce.first, por_reduce.second)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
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
  for (const char* model : MODELS) {
    register_deadlock(model);
    benchmark::RegisterBenchmark((std::string("BM_Formulas/") + model).c_str(), formulas, std::string(model))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  for (const char* model : TOO_BIG) {
    register_deadlock(model);
  }
  for (const char* model : NEW_RULES) {
    register_deadlock(model);
  }
  benchmark::RegisterBenchmark("BM_BlockHandover/one_thread", block_handover, false)->UseRealTime();
  benchmark::RegisterBenchmark("BM_BlockHandover/two_threads", block_handover, true)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
