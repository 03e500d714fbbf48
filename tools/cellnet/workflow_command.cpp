// SPDX-License-Identifier: Apache-2.0
// `cellnet workflow FLOW.yaml [-o NET.yaml]`: a work-flow graph (paper Fig. 13) as its conceptual net.
#include <iostream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "cellnet/net/workflow.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "net_input.hpp"

namespace cellnet::cli {
namespace {

class WorkflowCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "workflow",
        "Turn a work-flow graph (steps, the machine in charge of each, the flows between them, shared resources; "
        "paper Fig. 13) into its conceptual net: an action place per step, a transition per flow (shared where "
        "two machines meet), a mutex place per resource, an idle place per machine. Exit 1 with FILE:LINE:COL "
        "on a bad work flow");
    sub->add_option("FLOW", input_, "the work-flow file (.flow.yaml; format in nets/README.md)")->required();
    sub->add_option("-o,--output", output_, "the net file to write (default: stdout)");
    return sub;
  }

  int run() override {
    auto result = net::workflow_net(input_);
    if (!result.ok()) {
      std::cerr << base::format_compiler_style(result.diagnostics);
      return REFUSED;
    }
    const std::string text = "# The conceptual net of the work flow " + input_ +
                             ", made by `cellnet workflow`: change the work flow and make it again.\n" +
                             net::to_yaml(*result.net, output_);
    return write_output(output_, text) ? OK : REFUSED;
  }

 private:
  std::string input_;
  std::string output_;
};

}  // namespace

std::unique_ptr<Command> make_workflow_command() { return std::make_unique<WorkflowCommand>(); }

}  // namespace cellnet::cli
