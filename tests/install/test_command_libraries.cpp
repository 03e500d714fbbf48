// SPDX-License-Identifier: Apache-2.0
// The libraries only some commands need are loaded by those alone, from the program's own tree: OpenCV's image
// codecs by `vision detect` (a missing detector library is named with the directories searched), Graphviz by
// `export --to svg`, and Cyclone DDS by a cell that asks for it (`ros.topics`, `split.transport: dds`).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cycle_net.hpp"
#include "live_cell.hpp"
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

/// The binary alone in a tree of its own, `dir`/bin/cellnet (a hard link: /proc/self/exe names the link, so the
/// program looks beside it, where there is no lib/), and a way to run it there.
std::function<CommandResult(const std::string&)> alone_binary(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "bin");
  const std::filesystem::path binary = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  std::error_code ec;
  std::filesystem::create_hard_link(binary, dir / "bin/cellnet", ec);
  if (ec) std::filesystem::copy_file(binary, dir / "bin/cellnet");
  return [dir](const std::string& args) {
    const std::string command = "cd '" + dir.string() + "' && bin/cellnet " + args + " >out.txt 2>err.txt";
    const int status = std::system(command.c_str());
    return CommandResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_all(dir / "out.txt"),
                         read_all(dir / "err.txt")};
  };
}

TEST(CliVisionLibrary, AMissingLibraryIsNamedWithTheDirectoriesSearched) {
  const auto dir = scratch_dir();
  const auto run = alone_binary(dir);
  write_file(dir, "part.png", "not read: the library is looked for first\n");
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

/// A cell of one firing and no device that publishes its marking to ROS 2 (Cyclone DDS), in DDS domain of its own.
void write_ros_cell(const std::filesystem::path& dir) {
  write_file(dir, "net.yaml",
             "net: once\nplaces:\n  - {id: idle, tokens: 1}\n  - done\ntransitions:\n  - {id: go, in: [idle], out: "
             "[done]}\n");
  write_file(dir, "cell.yaml", "cell: " + unique_cell_name() + "\nnet: net.yaml\nros: {topics: true, domain: " +
                                   std::to_string(1 + getpid() % 200) + "}\n");
}

TEST(CliDdsLibrary, OnlyACellThatAsksForDdsLoadsCycloneDds) {
  const auto dir = scratch_dir();
  // Cyclone and what it pulls in (libssl, libcrypto, iceoryx): 2.8 MB resident that `analyze` has no use for.
  expect_none_loaded({"--version", "check pair.yaml", "analyze pair.yaml --require deadlock-free",
                      "sim pair.yaml --steps 3"},
                     {"libcellnet_ipc_dds.so", "libddsc", "libssl", "libcrypto", "iceoryx"}, dir);
  write_ros_cell(dir);
  const auto ros = run_cellnet("run cell.yaml --until-idle", dir, "LD_DEBUG=files");
  EXPECT_EQ(ros.exit_code, 0) << ros.out << ros.err;
  EXPECT_NE(ros.out.find("ROS 2 topics under rt/cellnet/"), std::string::npos) << ros.out;
  EXPECT_NE(ros.err.find("/libcellnet_ipc_dds.so"), std::string::npos) << ros.err;
  EXPECT_NE(ros.err.find("file=libddsc"), std::string::npos) << ros.err;
}

TEST(CliDdsLibrary, ACellThatAsksForDdsWithoutTheLibraryIsRefusedWithTheReason) {
  const auto dir = scratch_dir();
  const auto run = alone_binary(dir);
  write_ros_cell(dir);
  const auto missing = run("run cell.yaml --until-idle");
  EXPECT_EQ(missing.exit_code, 1) << missing.out << missing.err;
  const auto lib = (dir / "lib").lexically_normal().string();
  EXPECT_NE(missing.err.find("cell.yaml: error: ROS 2 topics of cell '"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("`ros.topics` needs Cyclone DDS, which cellnet cannot load: libcellnet_ipc_dds.so is "
                             "not installed: not found in " + lib + "/"),
            std::string::npos)
      << missing.err;
  EXPECT_NE(missing.err.find(", " + lib + " ("), std::string::npos) << missing.err;
  // A file of that name that is no library (longer than an ELF header): dlopen's own words.
  write_file(dir / "lib", "libcellnet_ipc_dds.so", std::string(256, '#') + "\n");
  const auto broken = run("run cell.yaml --until-idle");
  EXPECT_EQ(broken.exit_code, 1) << broken.out << broken.err;
  EXPECT_NE(broken.err.find(lib + "/libcellnet_ipc_dds.so: cannot load it: "), std::string::npos) << broken.err;
  EXPECT_NE(broken.err.find("invalid ELF header"), std::string::npos) << broken.err;
  std::filesystem::remove(dir / "lib/libcellnet_ipc_dds.so");
  // A split cell over DDS is refused at the same boundary, for its gates and for a part started alone.
  write_file(dir, "split.yaml",
             "net: twoparts\nplaces:\n  - {id: l0, tokens: 1, controller: left}\n  - {id: l1, controller: left}\n"
             "  - {id: r0, tokens: 1, controller: right}\n  - {id: r1, controller: right}\ntransitions:\n"
             "  - {id: lgo, in: [l0], out: [l1], controller: left}\n"
             "  - {id: rgo, in: [r0], out: [r1], controller: right}\n");
  write_file(dir, "split-cell.yaml", "cell: " + unique_cell_name() + "\nnet: split.yaml\n");
  const auto launched = run("run split-cell.yaml --split-by controller --transport dds --until-idle");
  EXPECT_EQ(launched.exit_code, 1) << launched.out << launched.err;
  EXPECT_NE(launched.out.find("controller left (process "), std::string::npos) << launched.out;
  EXPECT_NE(launched.err.find("`split.transport: dds` needs Cyclone DDS, which cellnet cannot load: "
                              "libcellnet_ipc_dds.so is not installed"),
            std::string::npos)
      << launched.err;
  const auto alone = run("run split-cell.yaml --part left --transport dds --until-idle");
  EXPECT_EQ(alone.exit_code, 3) << alone.out << alone.err;
  EXPECT_NE(alone.err.find("split-cell.yaml: error: cell '"), std::string::npos) << alone.err;
  EXPECT_NE(alone.err.find("a part started alone with `split.transport: dds` needs Cyclone DDS, which cellnet "
                           "cannot load: libcellnet_ipc_dds.so is not installed"),
            std::string::npos)
      << alone.err;
}

}  // namespace
}  // namespace cellnet::test
