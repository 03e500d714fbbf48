// SPDX-License-Identifier: Apache-2.0
// `cellnet check`, `export` and `sim` as a user runs them: exit codes, messages, output formats.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "run_command.hpp"

namespace cellnet::test {
namespace {

const char* const GOOD = R"(net: good
places:
  - {id: idle, tokens: 1}
  - {id: move, action: {device: arm, command: MOVE}}
transitions:
  - {id: go, in: [idle], out: [move], permissive: [start]}
  - {id: back, in: [move], out: [idle]}
)";

TEST(CliCheck, ValidNetExitsZero) {
  const auto dir = scratch_dir();
  write_file(dir, "good.yaml", GOOD);
  const auto r = run_cellnet("check good.yaml", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "good.yaml: ok (2 places, 2 transitions after expansion)\n");
}

TEST(CliCheck, BadNetExitsOneWithFileLineColumn) {
  const auto dir = scratch_dir();
  write_file(dir, "good.yaml", GOOD);
  write_file(dir, "bad.yaml", "places: [a]\ntransitions:\n  - {id: t, in: [b]}\n");
  const auto r = run_cellnet("check good.yaml bad.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "bad.yaml:3:18: error: transition 't' input 'b' is not a place of this net\n");
}

TEST(CliCheck, MissingArgumentIsAUsageError) {
  const auto r = run_cellnet("check", scratch_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("NET is required"), std::string::npos) << r.err;
}

TEST(CliCheck, UnknownSubcommandIsAUsageError) {
  const auto r = run_cellnet("frobnicate", scratch_dir());
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliHelp, HelpListsTheSubcommandsAndExitsZero) {
  const auto r = run_cellnet("--help", scratch_dir());
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"check", "export", "sim"}) EXPECT_NE(r.out.find(sub), std::string::npos) << r.out;
}

TEST(CliExport, DotIsWrittenToTheOutputFile) {
  const auto dir = scratch_dir();
  write_file(dir, "good.yaml", GOOD);
  const auto r = run_cellnet("export good.yaml --to dot -o good.dot", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_all(dir / "good.dot").rfind("digraph \"good\"", 0), 0U);
}

TEST(CliExport, UnknownFormatIsAUsageError) {
  const auto dir = scratch_dir();
  write_file(dir, "good.yaml", GOOD);
  EXPECT_EQ(run_cellnet("export good.yaml --to png", dir).exit_code, 2);
}

TEST(CliSim, JsonLinesCarryATypeAndEndWithASummary) {
  const auto dir = scratch_dir();
  write_file(dir, "good.yaml", GOOD);
  write_file(dir, "good.signals", "at 0 set start\nat 2.5 clear start\nauto arm 1\n");
  const auto r = run_cellnet("sim good.yaml --signals good.signals --json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  nlohmann::json last;
  int fires = 0;
  while (std::getline(lines, line)) {
    last = nlohmann::json::parse(line);
    ASSERT_TRUE(last.contains("type")) << line;
    if (last["type"] == "fire") ++fires;
  }
  EXPECT_EQ(fires, 6);
  EXPECT_EQ(last["type"], "summary");
  EXPECT_EQ(last["commands_per_device"]["arm"], 3);
  EXPECT_EQ(last["stop"], "quiescent");
}

TEST(CliSim, BadScriptIsRefusedWithItsLine) {
  const auto dir = scratch_dir();
  write_file(dir, "good.yaml", GOOD);
  write_file(dir, "bad.signals", "at 0 set start\nat 1 set strat\n");
  const auto r = run_cellnet("sim good.yaml --signals bad.signals", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "bad.signals:2:10: error: the net has no signal 'strat' (did you mean 'start'?)\n");
}

}  // namespace
}  // namespace cellnet::test
