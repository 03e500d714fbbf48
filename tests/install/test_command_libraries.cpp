// SPDX-License-Identifier: Apache-2.0
// The libraries only some commands need are loaded by those alone, from the program's own tree: OpenCV's image
// codecs by `vision detect` (a missing detector library is named with the directories searched), and Graphviz by
// `export --to svg`.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cycle_net.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

/// The dynamic loader's list of the files a command opened (LD_DEBUG=files writes it to stderr).
std::string files_loaded_by(const std::string& args, const std::filesystem::path& dir) {
  return run_cellnet(args, dir, "LD_DEBUG=files").err;
}

/// Runs each of `commands` in `dir` (which holds pair.yaml) and expects none of `absent` among the files it loaded.
void expect_none_loaded(const std::vector<std::string>& commands, const std::vector<std::string>& absent,
                        const std::filesystem::path& dir) {
  write_file(dir, "pair.yaml", CYCLE_NET);
  for (const auto& args : commands) {
    const auto loaded = files_loaded_by(args, dir);
    EXPECT_NE(loaded.find("file=libc.so.6"), std::string::npos) << args << ": no loader trace\n" << loaded;
    for (const auto& name : absent) EXPECT_EQ(loaded.find(name), std::string::npos) << args << ": " << name << "\n" << loaded;
  }
}

TEST(CliVisionLibrary, OnlyTheVisionCommandLoadsOpenCv) {
  const auto dir = scratch_dir();
  expect_none_loaded({"--version", "check pair.yaml", "analyze pair.yaml --require deadlock-free"},
                     {"opencv", "libcellnet_vision_command.so"}, dir);
  // The image is missing, so the command exits 1 after loading the detector: the loading is what is checked.
  const auto loaded = files_loaded_by("vision detect missing.png", dir);
  EXPECT_NE(loaded.find("libcellnet_vision_command.so"), std::string::npos) << loaded;
  EXPECT_NE(loaded.find("libopencv_imgcodecs"), std::string::npos) << loaded;
}

TEST(CliVisionLibrary, AMissingLibraryIsNamedWithTheDirectoriesSearched) {
  // The binary alone in a tree of its own (a hard link: /proc/self/exe names the link, so the program looks
  // beside it, where there is no lib/).
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir / "bin");
  const std::filesystem::path binary = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  std::error_code ec;
  std::filesystem::create_hard_link(binary, dir / "bin/cellnet", ec);
  if (ec) std::filesystem::copy_file(binary, dir / "bin/cellnet");
  write_file(dir, "part.png", "not read: the library is looked for first\n");
  const auto run = [&dir](const std::string& args) {
    const std::string command = "cd '" + dir.string() + "' && bin/cellnet " + args + " >out.txt 2>err.txt";
    const int status = std::system(command.c_str());
    return CommandResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_all(dir / "out.txt"),
                         read_all(dir / "err.txt")};
  };
  const auto missing = run("vision detect part.png --json");
  EXPECT_EQ(missing.exit_code, 1) << missing.out << missing.err;
  EXPECT_EQ(missing.out, "");
  const auto lib = (dir / "lib").lexically_normal().string();
  EXPECT_NE(missing.err.find("cellnet vision detect: libcellnet_vision_command.so is not installed: not found in "),
            std::string::npos)
      << missing.err;
  EXPECT_NE(missing.err.find(lib + "/"), std::string::npos) << missing.err;  // lib/<multiarch>/cellnet
  EXPECT_NE(missing.err.find(", " + lib + " ("), std::string::npos) << missing.err;  // a build tree's lib/
  // The command line is checked before the library is looked for: usage errors are still 2, --help still works.
  EXPECT_EQ(run("vision detect").exit_code, 2);
  EXPECT_EQ(run("vision detect a.png b.png --annotate out.png").exit_code, 2);
  const auto help = run("vision detect --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("--min-contrast"), std::string::npos) << help.out;
  // Every other command runs as before without it.
  write_file(dir, "pair.yaml", CYCLE_NET);
  const auto check = run("check pair.yaml");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

TEST(CliSvgLibrary, OnlyExportToSvgLoadsGraphviz) {
  if (!std::filesystem::exists(std::string(CELLNET_BINARY_DIR) + "/lib/libcellnet_svg_render.so")) {
    GTEST_SKIP() << "this build has no Graphviz (libgraphviz-dev)";
  }
  const auto dir = scratch_dir();
  expect_none_loaded({"check pair.yaml", "export pair.yaml --to dot"}, {"libgvc", "libcellnet_svg_render.so"}, dir);
  const auto svg = run_cellnet("export pair.yaml --to svg", dir, "LD_DEBUG=files");
  EXPECT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_NE(svg.out.find("<svg"), std::string::npos) << svg.out;
  EXPECT_NE(svg.err.find("libcellnet_svg_render.so"), std::string::npos) << svg.err;
  EXPECT_NE(svg.err.find("libgvc"), std::string::npos) << svg.err;
}

}  // namespace
}  // namespace cellnet::test
