// SPDX-License-Identifier: Apache-2.0
// `cellnet import FILE.pnml [-o NET.yaml]`: a PNML net as a cellnet YAML net.
#include <fstream>
#include <iostream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "cellnet/net/validate.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

class ImportCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("import", "Convert a PNML net into a cellnet YAML net");
    sub->add_option("FILE", input_, "the .pnml file")->required();
    sub->add_option("-o,--output", output_, "the YAML file to write (default: stdout)");
    return sub;
  }

  int run() override {
    auto result = net::read_pnml_file(input_);
    if (result.net) result.diagnostics.append(net::validate(*result.net));
    if (!result.ok()) {
      std::cerr << base::format_compiler_style(result.diagnostics);
      return REFUSED;
    }
    // The YAML file must say what the PNML file left to its own default.
    if (!result.net->semantics_given) result.net->semantics_given = result.net->semantics == net::Semantics::PT;
    const std::string text = net::to_yaml(*result.net, output_);
    if (output_.empty()) {
      std::cout << text;
      return OK;
    }
    std::ofstream out(output_, std::ios::binary);
    out << text;
    if (!out) {
      std::cerr << base::format_compiler_style({{output_}, "cannot write the YAML file"}) << "\n";
      return REFUSED;
    }
    return OK;
  }

 private:
  std::string input_;
  std::string output_;
};

}  // namespace

std::unique_ptr<Command> make_import_command() { return std::make_unique<ImportCommand>(); }

}  // namespace cellnet::cli
