// SPDX-License-Identifier: Apache-2.0
// Shell completion as installed: zsh loads tools/completion/_cellnet and completes as bash does, and both complete
// the transitions, places and signals of a running cell's net file (why, choose, signal, trace --break/--place).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "background_cellnet.hpp"
#include "live_cell.hpp"

namespace cellnet::test {
namespace {

const std::string COMPLETION_DIR = std::string(CELLNET_SOURCE_DIR) + "/tools/completion";

/// What `shell` (bash or zsh) offers for `words` (the last one being completed), one a line, run in `dir`.
std::string complete(const std::string& shell, const std::string& words, const std::filesystem::path& dir) {
  const std::string load =
      shell == "zsh" ? "fpath=('" + COMPLETION_DIR + "' $fpath)\nautoload -U compinit && compinit -u -D\n"
                       "[[ $_comps[cellnet] == _cellnet ]] || print 'compinit did not find _cellnet'\n"
                       "autoload -U +X bashcompinit && bashcompinit\n"
                     : "";
  write_file(dir, "complete.sh",
             load + "source '" + COMPLETION_DIR + "/cellnet.bash'\nCOMP_WORDS=(" + words +
                 ")\nCOMP_CWORD=$((${#COMP_WORDS[@]} - 1))\n_cellnet\nprintf '%s\\n' \"${COMPREPLY[@]}\"\n");
  const std::string command = "cd '" + dir.string() + "' && PATH='" + std::string(CELLNET_BINARY_DIR) +
                              "/bin':\"$PATH\" " + (shell == "zsh" ? "zsh -f" : "bash") +
                              " complete.sh >completed.txt 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << shell;
  return "\n" + read_all(dir / "completed.txt");
}

TEST(CliCompletion, ZshFindsTheCompletionOnItsFpathAndCompletesVerbsAndFlags) {
  const auto dir = scratch_dir();
  const std::string verbs = complete("zsh", "cellnet st", dir);
  EXPECT_NE(verbs.find("\nstatus\n"), std::string::npos) << verbs;
  EXPECT_NE(verbs.find("\nstop\n"), std::string::npos) << verbs;
  EXPECT_EQ(verbs.find("compinit did not find"), std::string::npos) << verbs;
  const std::string flags = complete("zsh", "cellnet run --res", dir);
  EXPECT_NE(flags.find("\n--resume-or-fresh\n"), std::string::npos) << flags;
}

TEST(CliCompletion, RunningCellsTransitionsPlacesAndSignalsAreCompletedFromItsNetFile) {
  const auto dir = scratch_dir();
  write_file(dir / "cell", "net.yaml",
             "net: named\nplaces:\n  - {id: idle, tokens: 1}\n  - id: heating\n    action: {device: timer, command: "
             "wait, params: {interval: 0.05}}\n  - hot\ntransitions:\n  - {id: warm_up, in: [idle], out: [heating], "
             "permissive: [start], inhibitive: [door_open]}\n  - {id: reached, in: [heating], out: [hot]}\n");
  const std::string cell = unique_cell_name();
  // The cell names its net relative to its own directory; the shell completes from another one.
  write_file(dir / "cell", "cell.yaml", "cell: " + cell + "\nnet: net.yaml\ndevices:\n  - {name: timer, plugin: timer}\n");
  BackgroundCellnet sut({"run", "cell.yaml"}, dir / "cell", "cell");
  ASSERT_TRUE(eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; }, std::chrono::seconds(60)))
      << sut.err();
  const auto elsewhere = dir / "elsewhere";
  std::filesystem::create_directories(elsewhere);
  for (const std::string shell : {"bash", "zsh"}) {
    const std::string why = complete(shell, "cellnet why " + cell + " ''", elsewhere);
    EXPECT_NE(why.find("\nwarm_up\n"), std::string::npos) << shell << why;
    EXPECT_NE(why.find("\nreached\n"), std::string::npos) << shell << why;
    EXPECT_EQ(why.find("\nidle\n"), std::string::npos) << shell << why;
    const std::string choose = complete(shell, "cellnet choose " + cell + " re", elsewhere);
    EXPECT_NE(choose.find("\nreached\n"), std::string::npos) << shell << choose;
    // bash filters by the word's start; zsh's compgen leaves that to compadd, which filters as it adds.
    if (shell == "bash") {
      EXPECT_EQ(choose.find("\nwarm_up\n"), std::string::npos) << choose;
    }
    const std::string signal = complete(shell, "cellnet signal " + cell + " ''", elsewhere);
    EXPECT_NE(signal.find("\nstart=\n"), std::string::npos) << shell << signal;
    EXPECT_NE(signal.find("\ndoor_open=\n"), std::string::npos) << shell << signal;
    const std::string places = complete(shell, "cellnet trace " + cell + " --place ''", elsewhere);
    EXPECT_NE(places.find("\nheating\n"), std::string::npos) << shell << places;
    EXPECT_NE(places.find("\nhot\n"), std::string::npos) << shell << places;
    const std::string breaks = complete(shell, "cellnet trace " + cell + " --break w", elsewhere);
    EXPECT_NE(breaks.find("\nwarm_up\n"), std::string::npos) << shell << breaks;
  }
  sut.signal(SIGTERM);
  EXPECT_EQ(sut.wait(), 0) << sut.err();
}

}  // namespace
}  // namespace cellnet::test
