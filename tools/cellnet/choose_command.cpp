// SPDX-License-Identifier: Apache-2.0
// `cellnet choose CELL TRANSITION [--json]`: the upper level's choice in an `external` conflict of a live cell
// (paper Fig. 6, 7).
#include <iostream>

#include "cell_client.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

class ChooseCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "choose",
        "The upper level's choice in an external conflict of a running cell: TRANSITION, a candidate that "
        "`cellnet status` lists under choices, fires next (exit 1 when it is no pending candidate)");
    sub->add_option("CELL", cell_, "cell name (a split cell's name reaches the controller that holds the conflict)")
        ->required();
    sub->add_option("TRANSITION", transition_, "the transition chosen")->required();
    sub->add_flag("--json", json_,
                  R"(the answer as one JSON object: {"chosen", "conflict", "candidates"} (a split cell's: )"
                  R"({"controller", "result": {...}}))");
    return sub;
  }
  int run() override {
    json answer;
    if (int rc = ask_cell(cell_, "choose", {{"transition", transition_}}, answer); rc != OK) return rc;
    if (json_) {
      std::cout << answer.dump() << "\n";
      return OK;
    }
    const json& result = answer.contains("result") ? answer["result"] : answer;
    std::string others;
    for (const auto& c : result.value("candidates", json::array())) {
      if (c.get<std::string>() != transition_) others += (others.empty() ? "" : ", ") + c.get<std::string>();
    }
    std::cout << cell_ << (answer.contains("controller") ? " (controller " + answer["controller"].get<std::string>() + ")" : "")
              << ": chose " << transition_ << " in the conflict at " << result.value("conflict", "?")
              << (others.empty() ? "" : " (not " + others + ")") << "\n";
    return OK;
  }

 private:
  std::string cell_;
  std::string transition_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_choose_command() { return std::make_unique<ChooseCommand>(); }

}  // namespace cellnet::cli
