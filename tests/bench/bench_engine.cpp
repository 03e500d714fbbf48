// SPDX-License-Identifier: Apache-2.0
// Firing rate of the event-driven engine on a ring of N places and N transitions holding one token,
// against the same compiled tables run by re-testing every transition after each firing.
#include <benchmark/benchmark.h>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/engine/engine.hpp"

namespace {

using namespace cellnet::engine;
using namespace cellnet::net;

std::shared_ptr<const CompiledNet> ring(std::size_t n) {
  Net net;
  net.name = "ring";
  for (std::size_t i = 0; i < n; ++i) {
    Place p;
    p.id = "p" + std::to_string(i);
    p.tokens = i == 0 ? 1 : 0;
    net.places.push_back(p);
  }
  for (std::size_t i = 0; i < n; ++i) {
    Transition t;
    t.id = "t" + std::to_string(i);
    t.inputs.push_back(Arc{"p" + std::to_string(i), 1, {}});
    t.outputs.push_back(Arc{"p" + std::to_string((i + 1) % n), 1, {}});
    net.transitions.push_back(t);
  }
  return compile(net);
}

void BM_FireRing(benchmark::State& state) {
  auto net = ring(static_cast<std::size_t>(state.range(0)));
  Engine engine(net);
  for (auto _ : state) {
    benchmark::DoNotOptimize(engine.step());
    engine.clear_outbox();  // the write phase's cheapest form: what happened is not looked at
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(engine.firings()));
  if (engine.firings() != static_cast<std::uint64_t>(state.iterations())) state.SkipWithError("a step did not fire");
}
BENCHMARK(BM_FireRing)->Arg(16)->Arg(1024)->Arg(65536);

/// The baseline: the same tables, every transition re-tested after each firing, the first enabled one fired.
class FullScanRunner {
 public:
  explicit FullScanRunner(std::shared_ptr<const CompiledNet> net) : net_(std::move(net)), tokens_(net_->initial) {}

  bool enabled(TransitionId t) const {
    for (const auto& a : net_->inputs[t]) {
      if (tokens_[a.place] < a.weight) return false;
    }
    for (const auto& a : net_->reads[t]) {
      if (tokens_[a.place] < a.weight) return false;
    }
    for (const auto& a : net_->outputs[t]) {
      const auto cap = net_->capacity[a.place];
      if (cap != UNBOUNDED && tokens_[a.place] + a.weight > cap) return false;
    }
    return net_->permissive[t].empty() && net_->inhibitive[t].empty();
  }

  bool step() {
    for (TransitionId t = 0; t < net_->transition_count(); ++t) {
      if (!enabled(t)) continue;
      for (const auto& a : net_->inputs[t]) tokens_[a.place] -= a.weight;
      for (const auto& a : net_->outputs[t]) tokens_[a.place] += a.weight;
      ++firings_;
      return true;
    }
    return false;
  }
  std::uint64_t firings() const { return firings_; }

 private:
  std::shared_ptr<const CompiledNet> net_;
  std::vector<std::uint32_t> tokens_;
  std::uint64_t firings_ = 0;
};

void BM_FireRingFullScan(benchmark::State& state) {
  FullScanRunner runner(ring(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) {
    benchmark::DoNotOptimize(runner.step());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(runner.firings()));
  if (runner.firings() != static_cast<std::uint64_t>(state.iterations())) state.SkipWithError("a step did not fire");
}
BENCHMARK(BM_FireRingFullScan)->Arg(16)->Arg(1024)->Arg(65536);

}  // namespace

BENCHMARK_MAIN();
