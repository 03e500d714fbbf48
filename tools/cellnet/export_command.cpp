// `cellnet export NET --to dot|pnml|table|yaml [-o FILE]`: the expanded net in another form.
#include <iostream>

#include "cellnet/core/compiled_net.hpp"
#include "cellnet/core/net_export.hpp"
#include "cellnet/core/pnml.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "net_input.hpp"

namespace cellnet::cli {
namespace {

class ExportCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("export", "Write the expanded net as Graphviz DOT, PNML, the compiled table, or YAML");
    sub->add_option("NET", net_, "net file")->required();
    sub->add_option("--to", format_, "output format")->required()->check(CLI::IsMember(formats()));
    sub->add_option("-o,--output", output_, "output file (default: standard output)");
    return sub;
  }

  int run() override {
    auto net = load_net_or_report(net_);
    if (!net) return REFUSED;
    std::string text;
    if (format_ == "yaml") {
      text = core::to_yaml(*net, output_);
    } else if (format_ == "pnml") {
      text = core::to_pnml(*net, output_);
    } else if (format_ == "dot") {
      text = core::to_dot(*core::compile(*net));
    } else {
      text = core::to_table(*core::compile(*net));
    }
    return write_output(output_, text) ? OK : REFUSED;
  }

 private:
  static std::vector<std::string> formats() { return {"dot", "pnml", "table", "yaml"}; }
  std::string net_;
  std::string format_;
  std::string output_;
};

}  // namespace

std::unique_ptr<Command> make_export_command() { return std::make_unique<ExportCommand>(); }

}  // namespace cellnet::cli
