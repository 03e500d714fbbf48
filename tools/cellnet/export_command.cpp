// SPDX-License-Identifier: Apache-2.0
// `cellnet export NET --to dot|svg|pnml|table|yaml [-o FILE]`: the expanded net in another form; with
// `--split-by controller`, one YAML net per controller and a composition index in the folder `-o DIR`.
#include <filesystem>
#include <iterator>
#include <iostream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/analysis/composition.hpp"
#include "cellnet/analysis/decomposition.hpp"
#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/net/io/pnml_writer.hpp"
#include "cellnet/net/io/table_writer.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "net_input.hpp"
#include "svg_render.hpp"

namespace cellnet::cli {
namespace {

namespace fs = std::filesystem;

class ExportCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("export", "Write the expanded net as Graphviz DOT, SVG (drawn by Graphviz's library), "
                                             "PNML, the compiled table, or YAML; or split it into one net per controller");
    sub->add_option("NET", net_, "net file")->required();
    sub->add_option("--to", format_, "output format")->required()->check(CLI::IsMember(formats()));
    sub->add_option("-o,--output", output_, "output file (default: standard output); with --split-by, the folder");
    sub->add_option("--split-by", split_by_,
                    "write one net per controller (paper Fig. 11) and composition.yaml into the folder -o DIR "
                    "(needs --to yaml)")
        ->check(CLI::IsMember({"controller"}));
    return sub;
  }

  int run() override {
    if (!split_by_.empty() && (format_ != "yaml" || output_.empty() || output_ == "-")) {
      std::cerr << "cellnet export: --split-by controller needs --to yaml and -o DIR\n";
      return USAGE;
    }
    auto net = load_net_or_report(net_);
    if (!net) return REFUSED;
    if (!split_by_.empty()) return split(*net);
    std::string text;
    if (format_ == "yaml") {
      text = net::to_yaml(*net, output_);
    } else if (format_ == "pnml") {
      text = net::to_pnml(*net, output_);
    } else if (format_ == "dot") {
      text = net::to_dot(*net::compile(*net));
    } else if (format_ == "svg") {
      std::string error;
      auto svg = render_svg(net::to_dot(*net::compile(*net)), error);
      if (!svg) {
        std::cerr << "cellnet export: --to svg: " << error << "\n";
        return svg_available() ? RUNTIME_FAULT : USAGE;
      }
      text = std::move(*svg);
    } else {
      text = net::to_table(*net::compile(*net));
    }
    return write_output(output_, text) ? OK : REFUSED;
  }

 private:
  int split(const net::Net& net) {
    auto result = analysis::decompose(net);
    if (!result.ok()) {
      std::cerr << base::format_compiler_style(result.diagnostics);
      return REFUSED;
    }
    const auto& d = *result.decomposition;
    std::error_code ec;
    fs::create_directories(output_, ec);
    if (ec) {
      std::cerr << base::format_compiler_style({{output_}, "cannot make the folder: " + ec.message()}) << "\n";
      return REFUSED;
    }
    std::vector<analysis::CompositionPart> parts;
    for (std::size_t i = 0; i < d.parts.size(); ++i) {
      std::string file = d.controllers[i];
      for (char& c : file) {
        if (c == '/' || c == '\\') c = '_';
      }
      file += ".yaml";
      const std::string path = (fs::path(output_) / file).string();
      if (!write_output(path, net::to_yaml(d.parts[i], path))) return REFUSED;
      parts.push_back({d.controllers[i], file});
    }
    // Relative to the folder when both lie under one top folder, so a checkout can move; absolute otherwise.
    const fs::path from = fs::absolute(output_).lexically_normal();
    const fs::path to = fs::absolute(net_).lexically_normal();
    const bool near = std::next(from.begin()) != from.end() && std::next(to.begin()) != to.end() &&
                      *std::next(from.begin()) == *std::next(to.begin());
    const std::string original = near ? to.lexically_relative(from).string() : to.string();
    const std::string index = (fs::path(output_) / analysis::COMPOSITION_INDEX).string();
    if (!write_output(index, analysis::to_composition_yaml(net.name, original, parts, d.gates))) {
      return REFUSED;
    }
    std::cout << "split " << net_ << " into " << d.parts.size() << " nets (" << d.shared.size()
              << " shared transitions made handshakes): " << index << "\n";
    return OK;
  }

  static std::vector<std::string> formats() { return {"dot", "pnml", "svg", "table", "yaml"}; }
  std::string net_;
  std::string format_;
  std::string output_;
  std::string split_by_;
};

}  // namespace

std::unique_ptr<Command> make_export_command() { return std::make_unique<ExportCommand>(); }

}  // namespace cellnet::cli
