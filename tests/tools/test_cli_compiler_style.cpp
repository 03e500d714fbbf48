// SPDX-License-Identifier: Apache-2.0
// Every command that reads a user's file reports what is wrong with it in the form compilers use
// (`FILE:LINE:COL: error: message`), so an editor's problem matcher ($gcc in VS Code, Emacs' compilation mode,
// Vim's quickfix) jumps to the place. One test per command, each on a file wrong in a way that command sees.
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

class CliCompilerStyle : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir();
    write_file(dir_, "bad.yaml", BAD_NET);
    write_file(dir_, "good.yaml", GOOD_NET);
  }
  std::filesystem::path dir_;
};

TEST_F(CliCompilerStyle, CheckAnalyzeExportAndSimReportABadNetAtItsLine) {
  for (const char* command : {"check", "analyze", "export --to dot", "sim"}) {
    const std::string verb = command;
    const auto space = verb.find(' ');
    const std::string args = verb.substr(0, space) + " bad.yaml" + (space == std::string::npos ? "" : verb.substr(space));
    expect_compiler_form(dir_, args, "bad.yaml", 3);
  }
}

TEST_F(CliCompilerStyle, AnalyzeReportsABadGatesFileAtItsLine) {
  write_file(dir_, "bad.gates", "# fixed gates\nstart maybe\n");
  expect_compiler_form(dir_, "analyze good.yaml --gates bad.gates", "bad.gates", 2);
  expect_compiler_form(dir_, "analyze good.yaml --gates missing.gates", "missing.gates");
}

TEST_F(CliCompilerStyle, SimReportsABadSignalsScriptAtItsLine) {
  write_file(dir_, "bad.signals", "at 0 set nothing_here\n");
  expect_compiler_form(dir_, "sim good.yaml --signals bad.signals", "bad.signals", 1);
}

TEST_F(CliCompilerStyle, RunReportsABadCellFileAndABadNetAtTheirLines) {
  write_file(dir_, "cell.yaml", "cell: style\nnet: good.yaml\nautostrat: true\n");
  expect_compiler_form(dir_, "run cell.yaml --until-idle", "cell.yaml", 3);
  write_file(dir_, "badnet.cell.yaml", "cell: style\nnet: bad.yaml\n");
  expect_compiler_form(dir_, "run badnet.cell.yaml --until-idle", "bad.yaml", 3);
}

TEST_F(CliCompilerStyle, ImportReportsAPnmlFileThatIsNotWellFormedAtItsLine) {
  write_file(dir_, "bad.pnml", "<pnml>\n  <net id=\"n\">\n</pnml>\n");
  expect_compiler_form(dir_, "import bad.pnml", "bad.pnml", 3);
}

TEST_F(CliCompilerStyle, WorkflowAndTranslateReportTheirFilesAtTheirLines) {
  write_file(dir_, "bad.flow.yaml", "machines: [{id: arm}]\nsteps:\n  - {id: pick, machine: arn}\n");
  expect_compiler_form(dir_, "workflow bad.flow.yaml", "bad.flow.yaml", 3);
  write_file(dir_, "bad.prg", "MOVE home\nGRAP\n");
  expect_compiler_form(dir_, "translate bad.prg --to val", "bad.prg", 2);
}

TEST_F(CliCompilerStyle, StatsReplayAndVisionReportFilesTheyCannotRead) {
  write_file(dir_, "bad.rec", "{\"type\": \"fire\"}\n");
  expect_compiler_form(dir_, "stats bad.rec", "bad.rec", 1);
  expect_compiler_form(dir_, "replay bad.rec", "bad.rec", 1);
  expect_compiler_form(dir_, "vision detect missing.png", "missing.png");
}

}  // namespace
}  // namespace cellnet::test
