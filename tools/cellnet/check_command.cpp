// SPDX-License-Identifier: Apache-2.0
// `cellnet check NET...`: validate nets, every problem as FILE:LINE:COL: error: message (the compilers' form,
// which editors' problem matchers read), or with --json as a list of diagnostics.
#include <iostream>
#include <nlohmann/json.hpp>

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
        "check", "Validate net files; print every problem as FILE:LINE:COL: error: message (exit 1 if any)");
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
        if (!quiet_ && !json_) {
          std::cout << path << ": ok (" << result.net->places.size() << " places, "
                    << result.net->transitions.size() << " transitions after expansion)\n";
        }
        continue;
      }
      all_ok = false;
      for (const auto& d : result.diagnostics.items()) {
        if (json_) {
          diagnostics.push_back({{"file", d.where.file},
                                 {"line", d.where.line},
                                 {"column", d.where.column},
                                 {"severity", base::to_string(base::Severity::ERROR)},
                                 {"message", d.message}});
        } else {
          std::cerr << base::format_compiler_style(d) << "\n";
        }
      }
    }
    // A message quoting bytes of a file that are not UTF-8 is written with them replaced, never thrown on.
    if (json_) std::cout << diagnostics.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return all_ok ? OK : REFUSED;
  }

 private:
  std::vector<std::string> nets_;
  bool quiet_ = false;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_check_command() { return std::make_unique<CheckCommand>(); }

}  // namespace cellnet::cli
