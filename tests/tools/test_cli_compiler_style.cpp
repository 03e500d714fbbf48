// SPDX-License-Identifier: Apache-2.0
// Every command that reads a user's file reports what is wrong with it in the form compilers use
// (`FILE:LINE:COL: error: message`), so an editor's problem matcher ($gcc in VS Code, Emacs' compilation mode,
// Vim's quickfix) jumps to the place. One case per command and file, each wrong in a way that command sees.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>

#include "run_command.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

/// A net whose transition puts a token into a place that does not exist (line 3, the `out` list).
constexpr const char* BAD_NET = "net: bad\nplaces: [{id: p, tokens: 1}]\ntransitions: [{id: t, in: [p], out: [q]}]\n";
constexpr const char* GOOD_NET = "net: good\nplaces: [{id: p, tokens: 1}, q]\ntransitions: [{id: t, in: [p], out: [q]}]\n";

/// Runs `cellnet ARGS` in dir and checks that it refused (exit 1) and that every line it wrote to stderr is
/// `FILE[:LINE[:COL]]: error: message`, the first one naming `file` (and its line when `line` > 0).
void expect_compiler_form(const std::filesystem::path& dir, const std::string& args, const std::string& file,
                          int line = 0) {
  const auto r = run_cellnet(args, dir);
  EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.out << r.err;
  ASSERT_FALSE(r.err.empty()) << args;
  static const std::regex form(R"(^[^ :][^:]*(:[0-9]+(:[0-9]+)?)?: (error|warning): \S.*$)");
  std::istringstream lines(r.err);
  std::string first;
  for (std::string text; std::getline(lines, text);) {
    if (first.empty()) first = text;
    EXPECT_TRUE(std::regex_match(text, form)) << args << ": not in the compilers' form: " << text;
  }
  const std::string prefix = file + (line > 0 ? ":" + std::to_string(line) + ":" : std::string(":"));
  EXPECT_EQ(first.rfind(prefix, 0), 0U) << args << ": the first line should begin with " << prefix << ": " << first;
}

/// One command on one wrong file: what to write, what to run, which file and line the first error names.
struct WrongFile {
  const char* name;       ///< the test's name
  const char* file;       ///< the wrong file written beside the nets (empty: none, it is missing)
  const char* text;
  const char* args;       ///< the command line
  const char* named;      ///< the file the first error names
  int line;               ///< and its line (0: none is known)
};

const WrongFile WRONG_FILES[] = {
    {"Check", "", "", "check bad.yaml", "bad.yaml", 3},
    {"Analyze", "", "", "analyze bad.yaml", "bad.yaml", 3},
    {"Export", "", "", "export bad.yaml --to dot", "bad.yaml", 3},
    {"Sim", "", "", "sim bad.yaml", "bad.yaml", 3},
    {"AnalyzeGates", "bad.gates", "# fixed gates\nstart maybe\n", "analyze good.yaml --gates bad.gates", "bad.gates", 2},
    {"AnalyzeMissingGates", "", "", "analyze good.yaml --gates missing.gates", "missing.gates", 0},
    {"SimSignals", "bad.signals", "at 0 set nothing_here\n", "sim good.yaml --signals bad.signals", "bad.signals", 1},
    {"RunCellFile", "cell.yaml", "cell: style\nnet: good.yaml\nautostrat: true\n", "run cell.yaml --until-idle",
     "cell.yaml", 3},
    {"RunNet", "badnet.cell.yaml", "cell: style\nnet: bad.yaml\n", "run badnet.cell.yaml --until-idle", "bad.yaml", 3},
    {"Import", "bad.pnml", "<pnml>\n  <net id=\"n\">\n</pnml>\n", "import bad.pnml", "bad.pnml", 3},
    {"Workflow", "bad.flow.yaml", "machines: [{id: arm}]\nsteps:\n  - {id: pick, machine: arn}\n",
     "workflow bad.flow.yaml", "bad.flow.yaml", 3},
    {"Translate", "bad.prg", "MOVE home\nGRAP\n", "translate bad.prg --to val", "bad.prg", 2},
    {"Stats", "bad.rec", "{\"type\": \"fire\"}\n", "stats bad.rec", "bad.rec", 1},
    {"Replay", "bad.rec", "{\"type\": \"fire\"}\n", "replay bad.rec", "bad.rec", 1},
    {"VisionDetect", "", "", "vision detect missing.png", "missing.png", 0},
};

class CliCompilerStyle : public ::testing::TestWithParam<WrongFile> {};

TEST_P(CliCompilerStyle, EveryErrorLineIsInTheCompilersFormAndTheFirstNamesTheFile) {
  const WrongFile& wrong = GetParam();
  const auto dir = scratch_dir();
  write_file(dir, "bad.yaml", BAD_NET);
  write_file(dir, "good.yaml", GOOD_NET);
  if (*wrong.file != '\0') write_file(dir, wrong.file, wrong.text);
  expect_compiler_form(dir, wrong.args, wrong.named, wrong.line);
}

INSTANTIATE_TEST_SUITE_P(EveryCommand, CliCompilerStyle, ::testing::ValuesIn(WRONG_FILES),
                         [](const ::testing::TestParamInfo<WrongFile>& tested) { return std::string(tested.param.name); });

}  // namespace
}  // namespace cellnet::test
