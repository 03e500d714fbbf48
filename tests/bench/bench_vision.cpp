// SPDX-License-Identifier: Apache-2.0
// The vision device's cost per IDENTIFY: rendering a simulated camera frame and detecting its parts, at
// the simulated camera's default 800 x 600 (the 400 x 300 mm table at 2 px/mm).
#include <benchmark/benchmark.h>

#include "cellnet/vision/part_detector.hpp"
#include "cellnet/vision/part_renderer.hpp"

namespace {

std::vector<cellnet::vision::RenderedPart> six_parts() {
  std::vector<cellnet::vision::RenderedPart> parts;
  for (int i = 0; i < 6; ++i) parts.push_back({130.0 + 270 * (i % 3), 150.0 + 300 * (i / 3), 30.0 * i, 120, 60});
  return parts;
}

void BM_DetectParts(benchmark::State& state) {
  const cv::Mat frame = cellnet::vision::render_parts(six_parts());
  for (auto _ : state) benchmark::DoNotOptimize(cellnet::vision::detect_parts(frame));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DetectParts)->Unit(benchmark::kMillisecond);

void BM_RenderSimulatedFrame(benchmark::State& state) {
  cellnet::vision::RenderOptions look;
  look.supersample = static_cast<int>(state.range(0));
  const auto parts = six_parts();
  for (auto _ : state) benchmark::DoNotOptimize(cellnet::vision::render_parts(parts, look));
}
BENCHMARK(BM_RenderSimulatedFrame)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
