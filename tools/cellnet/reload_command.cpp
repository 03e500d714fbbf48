// SPDX-License-Identifier: Apache-2.0
// `cellnet reload CELL NET`: sends a new net to a running cell, which checks it and swaps it in between two
// firings, or refuses it and keeps the old one.
#include <filesystem>
#include <iostream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/ipc/cell_directory.hpp"
#include "cell_client.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

/// The cell analyses the net before it answers; a net near the analysis's state limit takes a while.
constexpr std::chrono::seconds RELOAD_ANSWER_LIMIT{60};

/// The cell to ask: `cell`; or, when no cell of that name runs here, a controller of split cell `cell` running
/// here on its own (`--part C` without a launcher), through which the parts carry the reload of every part.
std::string cell_to_reload(const std::string& cell) {
  std::string part;
  for (const auto& found : ipc::find_cells()) {
    if (found.cell == cell) return cell;
    if (part.empty() && found.cell.starts_with(cell + ".")) part = found.cell;
  }
  return part.empty() ? cell : part;
}

class ReloadCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("reload", "Hot-reload the net of a running cell (refused nets leave the old one running)");
    sub->add_option("CELL", cell_, "cell name")->required();
    sub->add_option("NET", net_, "the new net file (its subnets and files resolve against it)")->required();
    sub->add_flag("--force", force_, "swap in a net whose analysis finds a reachable deadlock, contact situation or broken property");
    sub->add_flag("--json", json_, "the cell's answer as one JSON object ({\"error\": {code, message}} when refused)");
    return sub;
  }
  int run() override {
    json args{{"force", force_}};
    std::error_code ec;
    if (std::filesystem::is_directory(net_, ec) || !add_reload_net(args, net_)) {
      std::cerr << base::format_compiler_style({{net_}, "cannot open the net file"}) << "\n";
      return REFUSED;
    }
    json answer;
    const int rc = ask_cell(cell_to_reload(cell_), "reload", args, answer, RELOAD_ANSWER_LIMIT);
    if (json_) return print_json_answer(rc, cell_, answer);
    if (rc != OK) return rc;
    std::cout << cell_ << ": reloaded " << answer["old"]["name"].get<std::string>() << " ("
              << answer["old"]["hash"].get<std::string>() << ") -> " << answer["new"]["name"].get<std::string>()
              << " (" << answer["new"]["hash"].get<std::string>() << "), generation " << answer["generation"]
              << (answer.value("partial", false) ? "; analysis partial (state limit reached)" : "") << "\n";
    for (const auto& w : answer["warnings"]) std::cout << "warning (--force): " << w.get<std::string>() << "\n";
    return OK;
  }

 private:
  std::string cell_;
  std::string net_;
  bool force_ = false;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_reload_command() { return std::make_unique<ReloadCommand>(); }

}  // namespace cellnet::cli
