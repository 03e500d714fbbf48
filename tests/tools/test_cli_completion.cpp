// SPDX-License-Identifier: Apache-2.0
// Bash completion and man pages (issue 17): both come from the program's own help text, so they stay true.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "live_cell.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

/// The verbs `cellnet --help` lists.
std::vector<std::string> verbs() {
  const auto r = run_cellnet("--help", scratch_dir());
  std::istringstream lines(r.out);
  std::vector<std::string> out;
  bool listing = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) {
      listing = true;
    } else if (listing && line.size() > 2 && line.rfind("  ", 0) == 0 && line[2] >= 'a' && line[2] <= 'z') {
      out.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  return out;
}

/// What the completion offers for the words of a command line (the last one being completed), one a line.
std::string complete(const std::string& words, const std::filesystem::path& dir) {
  write_file(dir, "complete.sh",
             "source '" + std::string(CELLNET_SOURCE_DIR) + "/tools/completion/cellnet.bash'\n"
             "COMP_WORDS=(" + words + ")\nCOMP_CWORD=$((${#COMP_WORDS[@]} - 1))\n"
             "_cellnet\nprintf '%s\\n' \"${COMPREPLY[@]}\"\n");
  const std::string command = "cd '" + dir.string() + "' && PATH='" + std::string(CELLNET_BINARY_DIR) +
                              "/bin':\"$PATH\" bash complete.sh >completed.txt 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0);
  return "\n" + read_all(dir / "completed.txt");
}

TEST(CliCompletion, CompletesVerbsAndEachVerbsFlags) {
  const auto dir = scratch_dir();
  const std::string verbs_st = complete("cellnet st", dir);
  EXPECT_NE(verbs_st.find("\nstatus\n"), std::string::npos) << verbs_st;
  EXPECT_NE(verbs_st.find("\nstop\n"), std::string::npos) << verbs_st;
  EXPECT_EQ(verbs_st.find("\ncheck\n"), std::string::npos) << verbs_st;
  const std::string flags = complete("cellnet check --", dir);
  EXPECT_NE(flags.find("\n--json\n"), std::string::npos) << flags;
  EXPECT_NE(flags.find("\n--quiet\n"), std::string::npos) << flags;
  const std::string top = complete("cellnet --v", dir);
  EXPECT_NE(top.find("\n--version\n"), std::string::npos) << top;
}

TEST(CliCompletion, CompletesTheNamesOfCellsOnThisMachine) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell_name();
  const std::string path = "/dev/shm/cellnet." + cell + ".sock";
  ASSERT_NO_FATAL_FAILURE(leave_stale_socket(path));
  const std::string prefix = cell.substr(0, cell.size() - 3);
  for (const std::string& words : {"cellnet stop " + prefix, "cellnet signal --json " + prefix,
                                   "cellnet device --cell " + prefix}) {
    const std::string offered = complete(words, dir);
    EXPECT_NE(offered.find("\n" + cell + "\n"), std::string::npos) << words << ":" << offered;
  }
  // After the cell, signal's NAME=VALUE is not a cell name.
  EXPECT_EQ(complete("cellnet signal " + cell + " " + prefix, dir).find("\n" + cell + "\n"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(CliManPages, EveryVerbHasAPageWithItsOptions) {
  const std::filesystem::path man = std::filesystem::path(CELLNET_BINARY_DIR) / "share/man/man1";
  const std::string top = read_all(man / "cellnet.1");
  ASSERT_FALSE(top.empty()) << "no " << (man / "cellnet.1");
  EXPECT_EQ(top.rfind(".TH CELLNET 1 ", 0), 0U) << top.substr(0, 200);
  const auto all = verbs();
  ASSERT_GT(all.size(), 10U);
  for (const auto& verb : all) {
    const std::string page = read_all(man / ("cellnet-" + verb + ".1"));
    ASSERT_FALSE(page.empty()) << "no page for " << verb;
    std::string title = verb;
    for (auto& c : title) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    EXPECT_EQ(page.rfind(".TH CELLNET-" + title + " 1 ", 0), 0U) << page.substr(0, 200);
    EXPECT_NE(page.find(".SH SYNOPSIS\n.nf\ncellnet " + verb), std::string::npos) << page.substr(0, 400);
    EXPECT_NE(top.find("cellnet-" + verb + "(1)"), std::string::npos) << verb;
  }
  EXPECT_NE(read_all(man / "cellnet-check.1").find("--json"), std::string::npos);
  EXPECT_NE(read_all(man / "cellnet-stop.1").find("--timeout"), std::string::npos);
}

}  // namespace
}  // namespace cellnet::test
