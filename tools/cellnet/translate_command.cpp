// SPDX-License-Identifier: Apache-2.0
// `cellnet translate PROGRAM --to val [--positions FILE] [-o FILE]`: a sequence program in a robot
// controller's own language.
#include <filesystem>
#include <iostream>
#include <optional>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/program.hpp"
#include "cellnet/robot_language/val_translator.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "net_input.hpp"

namespace cellnet::cli {
namespace {

class TranslateCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("translate", "Translate a sequence program (robot language) to VAL II");
    sub->add_option("PROGRAM", program_, "sequence program file (.prg)")->required();
    sub->add_option("--to", language_, "target language")->required()->check(CLI::IsMember({"val"}));
    sub->add_option("--positions", positions_,
                    "the program's position data: positions given in joint angles become precision points (#name)");
    sub->add_option("-o,--output", output_, "output file (default: standard output)");
    return sub;
  }

  int run() override {
    const auto parse = robot::load_program(program_);
    if (!parse.ok()) {
      for (const auto& p : parse.problems) std::cerr << base::format_compiler_style(p) << "\n";
      return REFUSED;
    }
    std::optional<robot::PositionParse> positions;
    if (!positions_.empty()) {
      positions = robot::load_positions(positions_);
      if (!positions->ok()) {
        for (const auto& p : positions->problems) std::cerr << base::format_compiler_style(p) << "\n";
        return REFUSED;
      }
    }
    const auto translation = robot::to_val(*parse.program, std::filesystem::path(program_).stem().string(),
                                           positions ? &positions->table : nullptr);
    if (!translation.ok()) {
      for (const auto& p : translation.problems) std::cerr << base::format_compiler_style(p) << "\n";
      return REFUSED;
    }
    return write_output(output_, translation.text) ? OK : REFUSED;
  }

 private:
  std::string program_;
  std::string language_;
  std::string positions_;
  std::string output_;
};

}  // namespace

std::unique_ptr<Command> make_translate_command() { return std::make_unique<TranslateCommand>(); }

}  // namespace cellnet::cli
