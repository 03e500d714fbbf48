// SPDX-License-Identifier: Apache-2.0
// Where `cellnet run` finds plugins: CELLNET_PLUGIN_PATH first, plugin_dirs added to the program's own.
#include <gtest/gtest.h>

#include <filesystem>

#include "run_command.hpp"
#include "live_cell.hpp"

namespace cellnet::test {
namespace {

const char* const WAIT_NET = R"(net: waiting
places:
  - {id: idle, tokens: 1}
  - id: waiting
    action: {device: worker, command: wait, params: {interval: 0.05}, timeout: 5}
  - done
transitions:
  - {id: go, in: [idle], out: [waiting]}
  - {id: finish, in: [waiting], out: [done]}
)";

std::string write_cell(const std::filesystem::path& dir, const std::string& plugin_dirs, const std::string& plugin) {
  write_file(dir, "net.yaml", WAIT_NET);
  return write_file(dir, "cell.yaml",
                    "cell: " + unique_cell_name() + "\nnet: net.yaml\n" + plugin_dirs + "devices:\n  - {name: worker, plugin: " +
                        plugin + "}\nautostart: true\n");
}

/// A copy of the timer plugin under another name in `dir`, so only a search of `dir` can find it.
void copy_timer_as(const std::filesystem::path& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(CELLNET_BINARY_DIR) + "/lib/libcellnet_timer.so", dir / name,
                             std::filesystem::copy_options::overwrite_existing);
}

TEST(CliPluginPath, CellsPluginDirsAddToTheDefaultsSoTheBundledTimerIsStillFound) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir / "my-plugins");
  write_cell(dir, "plugin_dirs: [my-plugins]\n", "timer");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: done"), std::string::npos) << r.out;
}

TEST(CliPluginPath, PluginIsFoundThroughTheEnvironmentsColonSeparatedDirectories) {
  const auto dir = scratch_dir();
  copy_timer_as(dir / "second", "libcellnet_egg_timer.so");
  write_cell(dir, "", "egg_timer");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir,
                             "CELLNET_PLUGIN_PATH='" + (dir / "first").string() + ":" + (dir / "second").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: done"), std::string::npos) << r.out;
}

TEST(CliPluginPath, EnvironmentIsSearchedBeforeTheCellsDirectories) {
  const auto dir = scratch_dir();
  copy_timer_as(dir / "env", "libcellnet_egg_timer.so");
  // The cell's directory holds a file of that name that is no plugin: were it found first, the run would fail.
  write_file(dir / "cell-plugins", "libcellnet_egg_timer.so", "not a shared library\n");
  write_cell(dir, "plugin_dirs: [cell-plugins]\n", "egg_timer");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir, "CELLNET_PLUGIN_PATH='" + (dir / "env").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(CliPluginPath, PluginNotFoundNamesEveryDirectorySearched) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir / "mine");
  write_cell(dir, "plugin_dirs: [mine]\n", "teleporter");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir, "CELLNET_PLUGIN_PATH=/nowhere/a:/nowhere/b");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("no plugin named 'teleporter' in the plugin directories (/nowhere/a, /nowhere/b, " +
                       std::filesystem::weakly_canonical(dir / "mine").string() + ", "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(std::filesystem::weakly_canonical(std::string(CELLNET_BINARY_DIR) + "/lib").string()),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace cellnet::test
