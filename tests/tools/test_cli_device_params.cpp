// SPDX-License-Identifier: Apache-2.0
// Device parameters as a user meets them: a misspelt or ill-typed one in a cell file is refused before the cell
// starts, with the file's line and column; `cellnet device --plugin LIB --describe` lists what a plugin takes.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "live_cell.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

const char* const WAIT_NET = R"(net: wait
places:
  - {id: idle, tokens: 1}
  - {id: waiting, action: {device: timer, command: wait}}
  - done
transitions:
  - {id: go, in: [idle], out: [waiting]}
  - {id: finish, in: [waiting], out: [done]}
)";

/// Runs a cell to its end whose timer device has `params` (a YAML flow mapping's inside, on line 7 of cell.yaml).
CommandResult run_timer_cell(const std::string& params) {
  const auto dir = scratch_dir();
  write_file(dir, "net.yaml", WAIT_NET);
  write_file(dir, "cell.yaml",
             "cell: " + unique_cell_name() + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - name: timer\n    plugin: timer\n    params: {" + params +
                 "}\nautostart: true\n");
  return run_cellnet("run cell.yaml --until-idle", dir);
}

TEST(CliDeviceParams, MisspeltParameterIsRefusedWithItsLineAndASuggestion) {
  const auto r = run_timer_cell("defualt_interval: 0.05");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(r.err, "cell.yaml:7:14: error: device 'timer': unknown parameter 'defualt_interval' "
                   "(did you mean 'default_interval'?)\n");
  EXPECT_EQ(r.out.find("up:"), std::string::npos) << "the cell must not start: " << r.out;
}

TEST(CliDeviceParams, IllTypedParameterIsRefusedNamingTheTypeAndTheValue) {
  const auto r = run_timer_cell("default_interval: soon");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(r.err, "cell.yaml:7:14: error: device 'timer': parameter 'default_interval' must be a number of seconds >= 0, "
                   "not 'soon'\n");
}

TEST(CliDeviceParams, DeclaredParameterRunsTheCellAsBefore) {
  const auto r = run_timer_cell("default_interval: 0.05");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("final marking: done"), std::string::npos) << r.out;
}

TEST(CliDeviceDescribe, DescribePrintsOneLinePerParameterWithTypeDefaultAndHelp) {
  const auto r = run_cellnet("device --plugin timer --describe", scratch_dir());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "default_interval  seconds  1  how long a wait lasts whose command gives no interval\n");
}

TEST(CliDeviceDescribe, DescribeJsonIsAnArrayOfTheDeclaredParameters) {
  const auto r = run_cellnet("device --plugin " + std::string(CELLNET_BINARY_DIR) + "/lib/libcellnet_scripted.so "
                             "--describe --json", scratch_dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto sut = nlohmann::json::parse(r.out);
  ASSERT_TRUE(sut.is_array());
  const auto fail = std::find_if(sut.begin(), sut.end(), [](const auto& p) { return p["name"] == "fail.*"; });
  ASSERT_NE(fail, sut.end()) << r.out;
  EXPECT_EQ((*fail)["type"], "integer");
  EXPECT_TRUE((*fail)["default"].is_null());
  EXPECT_EQ((*fail)["min"], 1);
  EXPECT_FALSE((*fail)["help"].get<std::string>().empty());
}

TEST(CliDeviceDescribe, DescribeWithoutAPluginIsAUsageError) {
  const auto r = run_cellnet("device --describe", scratch_dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--describe needs --plugin LIB"), std::string::npos) << r.err;
}

TEST(CliDeviceDescribe, UnknownPluginNameIsRefused) {
  const auto r = run_cellnet("device --plugin teleporter --describe", scratch_dir());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no plugin named 'teleporter'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cellnet::test
