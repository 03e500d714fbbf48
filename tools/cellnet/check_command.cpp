// SPDX-License-Identifier: Apache-2.0
// `cellnet check NET...`: validate nets, every problem as FILE:LINE:COL: error: message (the compilers' form,
// which editors' problem matchers read), or with --json as a list of diagnostics.
#include <iostream>
#include <nlohmann/json.hpp>

#include "cellnet/analysis/refinement.hpp"
#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/load.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

class CheckCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "check", "Validate net files; print every problem as FILE:LINE:COL: error: message (exit 1 if any), and "
                 "a warning for each macro place whose subnet is no proper refinement (paper section 4.1)");
    sub->add_option("NET", nets_, "net files (.yaml, .pnml)")->required();
    sub->add_flag("-q,--quiet", quiet_, "print only errors");
    sub->add_flag("--json", json_,
                  "print one JSON list of diagnostics on stdout, each {file, line, column, severity, message} "
                  "(line and column 0 when unknown); [] when every net is valid");
    return sub;
  }

  int run() override {
    bool all_ok = true;
    nlohmann::json diagnostics = nlohmann::json::array();
    for (const auto& path : nets_) {
      auto result = net::load_net(path);
      if (result.ok()) {
        warn_improper_refinements(path, diagnostics);
        if (!quiet_ && !json_) {
          std::cout << path << ": ok (" << result.net->places.size() << " places, "
                    << result.net->transitions.size() << " transitions after expansion)\n";
        }
        continue;
      }
      all_ok = false;
      for (const auto& d : result.diagnostics.items()) report(d, base::Severity::ERROR, diagnostics);
    }
    // A message quoting bytes of a file that are not UTF-8 is written with them replaced, never thrown on.
    if (json_) std::cout << diagnostics.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return all_ok ? OK : REFUSED;
  }

 private:
  /// One diagnostic on stderr, or into the --json list.
  void report(const base::Diagnostic& d, base::Severity severity, nlohmann::json& diagnostics) const {
    if (json_) {
      diagnostics.push_back({{"file", d.where.file},
                             {"line", d.where.line},
                             {"column", d.where.column},
                             {"severity", base::to_string(severity)},
                             {"message", d.message}});
    } else {
      std::cerr << base::format_compiler_style(d, severity) << "\n";
    }
  }

  /// A warning for each macro place of a valid net whose subnet is no proper refinement (not an error: the
  /// expanded net still runs; `analyze --require refinement` makes it one).
  void warn_improper_refinements(const std::string& path, nlohmann::json& diagnostics) const {
    if (quiet_) return;
    const auto as_written = net::read_net_file(path);
    if (!as_written.net) return;
    for (const auto& c : analysis::check_refinements(*as_written.net, {})) {
      if (!c.proper.value_or(false)) report({c.where, analysis::describe(c)}, base::Severity::WARNING, diagnostics);
    }
  }

  std::vector<std::string> nets_;
  bool quiet_ = false;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_check_command() { return std::make_unique<CheckCommand>(); }

}  // namespace cellnet::cli
