// SPDX-License-Identifier: Apache-2.0
// PNML load speed (issue 17): BM_ParsePnml/<model> times parse_pnml on a file already in memory (the XML
// parser and the PNML reader, no disk), per CPU second, on the largest models of ../shared/mcc.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "cellnet/net/io/pnml_reader.hpp"

namespace {

const char* const MODELS[] = {"TokenRing-PT-015", "RwMutex-PT-r0010w0500", "StigmergyElection-PT-06a",
                              "Dekker-PT-015"};

std::string mcc_dir() {
  if (const char* env = std::getenv("CELLNET_MCC_DIR")) return env;
  return std::string(CELLNET_SOURCE_DIR) + "/../shared/mcc";
}

void parse_pnml(benchmark::State& state, const std::string& model) {
  const std::string path = mcc_dir() + "/models/" + model + ".pnml";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    state.SkipWithError(("model not found: " + path).c_str());
    return;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t places = 0;
  for (auto _ : state) {
    auto loaded = cellnet::net::parse_pnml(text, path);
    if (!loaded.ok()) {
      state.SkipWithError(("refused: " + loaded.diagnostics.to_string()).c_str());
      return;
    }
    places = loaded.net->places.size();
    benchmark::DoNotOptimize(places);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
  state.counters["places"] = static_cast<double>(places);
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* model : MODELS) {
    benchmark::RegisterBenchmark((std::string("BM_ParsePnml/") + model).c_str(), parse_pnml, std::string(model))
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
