// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the PNML reader (and its XML reader), the writer and a bounded analysis must never
// crash, hang or leak on any input; what the reader accepts must survive a write-and-read round trip.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/net/io/pnml_writer.hpp"
#include "cellnet/net/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto result = cellnet::net::parse_pnml(text, "fuzz.pnml");
  if (!result.net) return 0;
  const std::string written = cellnet::net::to_pnml(*result.net);
  auto again = cellnet::net::parse_pnml(written, "again.pnml");
  if (!again.ok()) std::abort();  // the writer produced something its own reader refuses
  if (!cellnet::net::validate(*result.net).ok()) return 0;
  bool flat = true;
  for (const auto& p : result.net->places) flat = flat && p.subnet.empty();
  if (!flat) return 0;
  cellnet::analysis::AnalysisOptions options;
  options.max_states = 256;
  options.max_invariants = 16;
  (void)cellnet::analysis::analyze(*cellnet::net::compile(*result.net), options);
  return 0;
}
