// SPDX-License-Identifier: Apache-2.0
// Parses argv and hands over to the one subcommand named; maps errors to the exit codes of DESIGN.md.
#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "version.hpp"

namespace cellnet::cli {

int run(int argc, char** argv) {
  CLI::App app{"cellnet: a supervisory controller for multi-robot work cells, programmed as Petri nets.\n"
               "Exit codes: 0 ok, 1 input refused, 2 usage, 3 runtime fault, 4 --require failed, 5 no such cell."};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", version_text(), "the project version and the git revision it was built from");
  auto commands = all_commands();
  std::vector<CLI::App*> subs;
  for (auto& cmd : commands) subs.push_back(cmd->add(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return USAGE;
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (!subs[i]->parsed()) continue;
    try {
      return commands[i]->run();
    } catch (const std::exception& e) {
      std::cerr << "cellnet: " << e.what() << "\n";
      return REFUSED;
    }
  }
  return USAGE;
}

}  // namespace cellnet::cli
