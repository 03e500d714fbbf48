// SPDX-License-Identifier: Apache-2.0
// `cellnet export --split-by controller` and `cellnet analyze --composed` as a user runs them: the parts
// check on their own, the composition is compared with the original, and `--require equivalent` gates on it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdlib>

#include "background_cellnet.hpp"
#include "racy_shared_transition.hpp"
#include "run_command.hpp"
#include "switches_net.hpp"

namespace cellnet::test {
namespace {

TEST(CliSplit, Fig11aSplitsIntoPartsThatCheckAndComposeEquivalently) {
  const auto dir = scratch_dir();
  const auto split = run_cellnet("export '" + source_path("nets/fig11a_shared_transition.yaml") +
                                     "' --to yaml --split-by controller -o parts", dir);
  ASSERT_EQ(split.exit_code, 0) << split.err;
  for (const char* part : {"parts/arm.yaml", "parts/mobile.yaml"}) {
    const auto check = run_cellnet(std::string("check ") + part, dir);
    EXPECT_EQ(check.exit_code, 0) << part << ": " << check.err;
  }
  const auto index = read_all(dir / "parts" / "composition.yaml");
  EXPECT_NE(index.find("original: \"../"), std::string::npos) << index;
  EXPECT_NE(index.find("place:handover/ready_mobile"), std::string::npos) << index;

  const auto r = run_cellnet("analyze --composed parts --json --quiet --require equivalent,deadlock-free", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["composition"]["equivalent"], true);
  EXPECT_EQ(j["composition"]["missing_count"], 0);
  EXPECT_GT(j["states"].get<int>(), j["composition"]["original_states"].get<int>());
  // The index file itself works as well as its folder.
  EXPECT_EQ(run_cellnet("analyze --composed parts/composition.yaml --quiet --require equivalent", dir).exit_code, 0);
}

/// What `cellnet ARGS` in dir writes to a terminal (stdout and stderr together): run under script(1), which
/// gives it a pseudo-terminal.
std::string on_a_terminal(const std::string& args, const std::filesystem::path& dir) {
  const auto out = dir / "terminal.txt";
  const std::string inner = "cd '" + dir.string() + "' && '" + std::string(CELLNET_BINARY_DIR) + "/bin/cellnet' " + args;
  const std::string command = "script -qec \"" + inner + "\" /dev/null >'" + out.string() + "' 2>&1 </dev/null";
  [[maybe_unused]] const int status = std::system(command.c_str());  // the output says what happened
  return read_all(out);
}

TEST(CliSplit, EquivalenceCheckShowsItsPhasesOnATerminalAndNowhereElse) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) (util-linux) is not installed";
  const auto dir = scratch_dir();
  ASSERT_EQ(run_cellnet("export '" + source_path("nets/fig11a_shared_transition.yaml") +
                            "' --to yaml --split-by controller -o parts",
                        dir)
                .exit_code,
            0);
  const std::string shown = on_a_terminal("analyze --composed parts", dir);
  EXPECT_NE(shown.find("analyze: equivalence: exploring the original net, 0 states"), std::string::npos) << shown;
  EXPECT_NE(shown.find("analyze: equivalence: exploring the composed net, 0 states"), std::string::npos) << shown;
  // Like the plain search's line: the pace and the memory in use.
  EXPECT_NE(shown.find(" states/s, "), std::string::npos) << shown;
  EXPECT_NE(shown.find(" MiB in use"), std::string::npos) << shown;
  EXPECT_NE(shown.find("analyze: equivalence: comparing the two state spaces ("), std::string::npos) << shown;
  EXPECT_EQ(on_a_terminal("analyze --composed parts --quiet", dir).find("analyze: "), std::string::npos);
  const auto piped = run_cellnet("analyze --composed parts", dir);
  EXPECT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find("analyze: "), std::string::npos) << piped.err;
}

TEST(CliSplit, CarryingNetSplitsIntoFourPartsThatEachCheck) {
  const auto dir = scratch_dir();
  ASSERT_EQ(run_cellnet("export '" + source_path("nets/carrying.yaml") + "' --to yaml --split-by controller -o parts", dir)
                .exit_code,
            0);
  for (const char* part : {"parts/arm.yaml", "parts/mobile.yaml", "parts/trajectory.yaml", "parts/tracking.yaml"}) {
    const auto check = run_cellnet(std::string("check ") + part, dir);
    EXPECT_EQ(check.exit_code, 0) << part << ": " << check.err;
  }
  // Issue 18 item 7: the four-controller split answers `equivalent` (the reduced search stores about a thousand
  // markings); `--require equivalent` alone runs no search of the composed net's own.
  const auto r = run_cellnet("analyze --composed parts --json --quiet --require equivalent", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["composition"]["equivalent"], true);
  EXPECT_EQ(j["composition"]["partial"], false);
  EXPECT_EQ(j["composition"]["reduced"], true);
  EXPECT_EQ(j["composition"]["quiescent_states"], 282);
  EXPECT_EQ(j["states"], 0);
  // A bounded check says so instead of guessing: partial, with the limit that stopped it.
  const auto bounded = run_cellnet("analyze --composed parts --json --quiet --max-states 500 --require equivalent", dir);
  EXPECT_EQ(bounded.exit_code, 4) << bounded.err;
  const auto b = nlohmann::json::parse(bounded.out);
  EXPECT_TRUE(b["composition"]["equivalent"].is_null());
  EXPECT_EQ(b["composition"]["partial"], true);
  EXPECT_EQ(b["composition"]["partial_reason"], "max-states");
  EXPECT_EQ(b["composition"]["composed_states"], 500);
  const auto text = run_cellnet("analyze --composed parts --quiet --max-memory 1M --require equivalent", dir);
  EXPECT_EQ(text.exit_code, 4) << text.err;
  EXPECT_NE(text.out.find("equivalent: unknown (partial: --max-memory reached)"), std::string::npos) << text.out;
}

TEST(CliSplit, AnInterruptedEquivalenceCheckPrintsWhatIsKnownAsPartial) {
  const auto dir = scratch_dir();
  write_file(dir, "s.yaml", switches(40, true));  // 2^41 markings: the check runs until it is stopped
  ASSERT_EQ(run_cellnet("export s.yaml --to yaml --split-by controller -o parts", dir).exit_code, 0);
  BackgroundCellnet sut({"analyze", "--composed", "parts", "--json", "--require", "equivalent", "--max-memory", "1G",
                         "--progress"},
                        dir, "analyze");
  // The progress line shows the check is running (and the handler is in place).
  ASSERT_TRUE(eventually([&] { return sut.err().find("states/s") != std::string::npos; }, std::chrono::seconds(120)))
      << sut.err();
  sut.signal(SIGINT);
  ASSERT_EQ(sut.wait(std::chrono::seconds(60)), 4) << sut.err();
  const auto j = nlohmann::json::parse(sut.out());
  EXPECT_TRUE(j["composition"]["equivalent"].is_null());
  EXPECT_EQ(j["composition"]["partial"], true);
  EXPECT_EQ(j["composition"]["partial_reason"], "interrupted");
  EXPECT_GT(j["composition"]["original_states"].get<std::uint64_t>(), 0U);
  EXPECT_NE(sut.err().find("required property 'equivalent' could not be shown"), std::string::npos) << sut.err();
}

TEST(CliSplit, ACompositionThatCanGetStuckFailsRequireEquivalentWithExitFour) {
  const auto dir = scratch_dir();
  write_file(dir, "racy.yaml", RACY_SHARED_TRANSITION);
  ASSERT_EQ(run_cellnet("export racy.yaml --to yaml --split-by controller -o parts", dir).exit_code, 0);
  const auto r = run_cellnet("analyze --composed parts --json --quiet --require equivalent", dir);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["composition"]["equivalent"], false);
  EXPECT_GT(j["composition"]["stuck_count"].get<int>(), 0);
  EXPECT_NE(r.err.find("required property 'equivalent' does not hold"), std::string::npos) << r.err;
}

TEST(CliSplit, SplitWithoutAnOutputFolderIsAUsageError) {
  const auto dir = scratch_dir();
  EXPECT_EQ(run_cellnet("export '" + source_path("nets/fig11a_shared_transition.yaml") + "' --to yaml --split-by controller", dir)
                .exit_code,
            2);
}

TEST(CliSplit, ANetWithAnUntaggedPlaceIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir, "untagged.yaml", "net: u\nplaces:\n  - {id: a, tokens: 1}\ntransitions:\n  - {id: t, in: [a]}\n");
  const auto r = run_cellnet("export untagged.yaml --to yaml --split-by controller -o parts", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("untagged.yaml:3:"), std::string::npos) << r.err;
}

TEST(CliSplit, AnalyzeWithBothNetAndComposedIsAUsageError) {
  const auto dir = scratch_dir();
  EXPECT_EQ(run_cellnet("analyze x.yaml --composed parts", dir).exit_code, 2);
}

}  // namespace
}  // namespace cellnet::test
