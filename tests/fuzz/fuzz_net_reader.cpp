// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the YAML net reader, the validator, the compiler, the signals-script parser and the work-flow
// reader (with the conceptual net it makes) must never crash, hang or leak on any input.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/derived_signal.hpp"
#include "cellnet/engine/engine.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/engine/sim_script.hpp"
#include "cellnet/net/io/yaml_reader.hpp"
#include "cellnet/net/validate.hpp"
#include "cellnet/net/workflow.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto result = cellnet::net::parse_net_yaml(text, "fuzz.yaml");
  if (result.net) {
    auto problems = cellnet::net::validate(*result.net);
    cellnet::net::validate_derived(*result.net, problems);
    // Only nets without subnets compile as they are; a valid one must also run a few steps.
    bool flat = true;
    for (const auto& p : result.net->places) flat = flat && p.subnet.empty();
    if (problems.ok() && flat) {
      cellnet::engine::Engine engine(cellnet::net::compile(*result.net));
      engine.run(64);
    }
  }
  (void)cellnet::engine::parse_sim_script(text, "fuzz.signals");
  // A work flow the reader accepts must become a net the validator can judge.
  if (auto flow = cellnet::net::parse_workflow(text, "fuzz.flow.yaml"); flow.workflow && flow.diagnostics.ok()) {
    const auto conceptual = cellnet::net::conceptual_net(*flow.workflow);
    (void)cellnet::net::validate(conceptual);
  }
  return 0;
}
