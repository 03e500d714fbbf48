// SPDX-License-Identifier: Apache-2.0
// `cellnet why CELL TRANSITION`: which clause of the enabling rule keeps a transition of a live cell from firing.
#include <iostream>

#include "cell_client.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

class WhyCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "why", "Which clause of the enabling rule keeps a transition of a running cell from firing now");
    sub->add_option("CELL", cell_, "cell name")->required();
    sub->add_option("TRANSITION", transition_, "transition id, as `cellnet export NET --to table` lists them")
        ->required();
    sub->add_flag("--json", json_, R"(one JSON object: {"transition", "enabled", "clauses": [{"clause", "subject", "text"}]})");
    return sub;
  }
  int run() override {
    json answer;
    if (int rc = ask_cell(cell_, "why", {{"transition", transition_}}, answer); rc != OK) return rc;
    if (json_) {
      std::cout << answer.dump() << "\n";
      return OK;
    }
    const auto& clauses = answer["clauses"];
    if (clauses.empty()) {
      std::cout << transition_ << " may fire now (it fires at the engine's next step)\n";
      return OK;
    }
    std::cout << transition_ << (answer.value("enabled", false) ? " is enabled but waits:\n" : " cannot fire now:\n");
    for (const auto& c : clauses) std::cout << "  " << c["text"].get<std::string>() << "\n";
    return OK;
  }

 private:
  std::string cell_;
  std::string transition_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_why_command() { return std::make_unique<WhyCommand>(); }

}  // namespace cellnet::cli
