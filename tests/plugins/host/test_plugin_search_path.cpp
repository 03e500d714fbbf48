// SPDX-License-Identifier: Apache-2.0
// The plugin search path: CELLNET_PLUGIN_PATH first, a cell file's plugin_dirs next, the program's own last.
#include "cellnet/plugin_host/plugin_search_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace cellnet::plugin {
namespace {

using Dirs = std::vector<std::string>;

TEST(PluginSearchPath, ColonListSplitsInOrderAndSkipsEmptyEntries) {
  EXPECT_EQ(split_plugin_path("/a::/b/c:"), (Dirs{"/a", "/b/c"}));
  EXPECT_EQ(split_plugin_path(""), Dirs{});
  EXPECT_EQ(split_plugin_path(":"), Dirs{});
  EXPECT_EQ(split_plugin_path("rel"), Dirs{"rel"});
}

TEST(PluginSearchPath, InstalledProgramFindsTheMultiarchPluginDirectoryBesideItsBinDirectory) {
  const auto sut = default_plugin_dirs("/opt/x/usr/bin/cellnet");
  ASSERT_EQ(sut.size(), 2U);
  // GNUInstallDirs' libdir of this build (lib/<multiarch> on Debian) with cellnet/ under it.
  EXPECT_EQ(sut[0].rfind("/opt/x/usr/lib", 0), 0U) << sut[0];
  EXPECT_EQ(sut[0].substr(sut[0].size() - 8), "/cellnet") << sut[0];
  EXPECT_EQ(sut[1], "/opt/x/usr/lib");
}

TEST(PluginSearchPath, EnvironmentComesFirstAndTheCellsDirectoriesAddToTheDefaults) {
  const auto sut = plugin_search_path({"/env/a", "/env/b"}, {"/cell/plugins"}, "/p/bin/cellnet");
  const auto defaults = default_plugin_dirs("/p/bin/cellnet");
  Dirs expected{"/env/a", "/env/b", "/cell/plugins"};
  expected.insert(expected.end(), defaults.begin(), defaults.end());
  EXPECT_EQ(sut, expected);
}

TEST(PluginSearchPath, DirectoryNamedTwiceIsSearchedOnceAtItsFirstPlace) {
  const auto sut = plugin_search_path({"/p/lib"}, {"/cell", "/p/lib"}, "/p/bin/cellnet");
  EXPECT_EQ(sut[0], "/p/lib");
  EXPECT_EQ(sut[1], "/cell");
  EXPECT_EQ(std::count(sut.begin(), sut.end(), "/p/lib"), 1);
}

TEST(PluginSearchPath, UnknownProgramLeavesOnlyTheGivenDirectories) {
  EXPECT_EQ(plugin_search_path({}, {"/cell"}, ""), Dirs{"/cell"});
}

}  // namespace
}  // namespace cellnet::plugin
