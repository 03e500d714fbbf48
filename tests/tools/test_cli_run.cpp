// SPDX-License-Identifier: Apache-2.0
// `cellnet run` with real plugins and real shared memory, and the live commands against it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/runtime/run.hpp"
#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/runtime/trace_events.hpp"
#include "cellnet/ipc/names.hpp"
#include "live_cell.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

const char* const TIMED_NET = R"(net: timed
places:
  - {id: idle, tokens: 1}
  - id: first
    action: {device: timer, command: wait, params: {interval: INTERVAL}, timeout: 2}
  - id: second
    action: {device: timer, command: wait, params: {interval: 0.05}}
  - done
transitions:
  - {id: go, in: [idle], out: [first], permissive: [start]}
  - {id: next, in: [first], out: [second]}
  - {id: finish, in: [second], out: [done]}
HANDLER)";

std::string cell_name() { return unique_cell_name(); }

std::string write_cell(const std::filesystem::path& dir, const std::string& interval, bool autostart,
                       const std::string& handler = "") {
  std::string net = TIMED_NET;
  net.replace(net.find("INTERVAL"), 8, interval);
  net.replace(net.find("HANDLER"), 7, handler);
  write_file(dir, "net.yaml", net);
  const std::string cell = cell_name();
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: timer, plugin: timer}\nautostart: " + (autostart ? "true" : "false") +
                 "\n");
  return cell;
}

TEST(CliRun, UntilIdleRunsTheTimedNetToItsEndAndExitsZero) {
  const auto dir = scratch_dir();
  write_cell(dir, "0.1", true);
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("3 firings, commands: timer 2, alarms: 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: done"), std::string::npos) << r.out;
}

TEST(CliRun, UnhandledTimeoutAlarmExitsThree) {
  const auto dir = scratch_dir();
  write_cell(dir, "30", true);
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("ALARM timeout:first (place first): no transition of the net handles it"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("unhandled alarm: timeout:first"), std::string::npos) << r.out;
}

TEST(CliRun, HandledTimeoutAlarmLetsTheNetRecover) {
  const auto dir = scratch_dir();
  write_cell(dir, "30", true, "  - {id: recover, in: [first], out: [done], permissive: [\"timeout:first\"]}\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ALARM timeout:first"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: done"), std::string::npos) << r.out;
}

TEST(CliRun, SetOverrideReachesTheConfiguration) {
  const auto dir = scratch_dir();
  write_cell(dir, "0.05", false);
  // Without autostart nothing would fire; the override turns it on.
  const auto r = run_cellnet("run cell.yaml --until-idle --set autostart=true", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("3 firings"), std::string::npos) << r.out;
}

TEST(CliRun, DeviceMissingFromTheConfigurationIsRefused) {
  const auto dir = scratch_dir();
  write_cell(dir, "0.1", true);
  write_file(dir, "cell.yaml", "cell: " + cell_name() + "\nnet: net.yaml\ndevices: []\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("net.yaml:5:13: error: action names device 'timer', which cell"), std::string::npos) << r.err;
}

TEST(CliRun, PluginPathOutsideThePluginDirectoriesIsRefused) {
  const auto dir = scratch_dir();
  write_cell(dir, "0.1", true);
  // A real plugin, but in a directory that is neither the cell's nor one of the program's own.
  std::filesystem::create_directories(dir / "elsewhere");
  std::filesystem::copy_file(std::string(CELLNET_BINARY_DIR) + "/lib/libcellnet_timer.so",
                             dir / "elsewhere" / "libcellnet_timer.so");
  write_file(dir, "cell.yaml",
             "cell: " + cell_name() +
                 "\nnet: net.yaml\nplugin_dirs: [plugins]\ndevices:\n  - {name: timer, plugin: elsewhere/libcellnet_timer.so}\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is outside the configured plugin directories"), std::string::npos) << r.err;
}

TEST(CliRun, BadConfigurationIsRefusedWithItsLine) {
  const auto dir = scratch_dir();
  write_file(dir, "cell.yaml", "cell: x\nnet: net.yaml\ndevices:\n  - {name: timer, mode: sideways}\n");
  const auto r = run_cellnet("run cell.yaml", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "cell.yaml:4:25: error: unknown mode 'sideways' (expected in_process or process)\n");
}

TEST(CliLive, StatusOfACellThatDoesNotRunExitsFive) {
  const auto r = run_cellnet("status nosuchcell" + std::to_string(getpid()), scratch_dir());
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_NE(r.err.find("no running cell named"), std::string::npos);
}

TEST(CliLive, OperatorSignalStartsTheCellAndStatusShowsIt) {
  const auto dir = scratch_dir();
  const std::string cell = write_cell(dir, "0.05", false);
  const std::string binary = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::chdir(dir.c_str());
    std::freopen("run.log", "w", stdout);
    execl(binary.c_str(), binary.c_str(), "run", "cell.yaml", static_cast<char*>(nullptr));
    _exit(127);
  }
  CommandResult status;
  for (int i = 0; i < 100; ++i) {  // wait until the cell is up
    status = run_cellnet("status " + cell + " --json", dir);
    if (status.exit_code == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(status.exit_code, 0) << status.err;
  auto before = nlohmann::json::parse(status.out);
  EXPECT_EQ(before["cell"], cell);
  EXPECT_EQ(before["marking"]["idle"], 1);
  EXPECT_EQ(before["devices"][0]["state"], "attached");
  EXPECT_EQ(run_cellnet("signal " + cell + " strat=1", dir).exit_code, 1);
  EXPECT_EQ(run_cellnet("signal " + cell + " start=maybe", dir).exit_code, 2);
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  nlohmann::json after;
  for (int i = 0; i < 100; ++i) {
    after = nlohmann::json::parse(run_cellnet("status " + cell + " --json", dir).out);
    if (after["marking"]["done"] == 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(after["marking"]["done"], 1);
  EXPECT_EQ(after["firings"], 3);
  EXPECT_EQ(run_cellnet("ack " + cell + " timeout:first", dir).exit_code, 1);
  kill(child, SIGTERM);
  int wstatus = 0;
  waitpid(child, &wstatus, 0);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0);
  EXPECT_NE(read_all(dir / "run.log").find("stopping on request"), std::string::npos);
  EXPECT_EQ(run_cellnet("status " + cell, dir).exit_code, 5) << "the control socket goes with the supervisor";
}

}  // namespace
}  // namespace cellnet::test

namespace cellnet::test {
namespace {

TEST(CliRunProcess, KilledDeviceProcessRaisesTheAlarmAndTheCellContinuesAfterAck) {
  const auto dir = scratch_dir();
  write_file(dir, "net.yaml", R"(net: crash
places:
  - {id: idle, tokens: 1}
  - id: first
    action: {device: timer, command: wait, params: {interval: 60}}
  - recovering
  - id: second
    action: {device: timer, command: wait, params: {interval: 0.05}}
  - done
transitions:
  - {id: go, in: [idle], out: [first], permissive: [start]}
  - {id: next, in: [first], out: [second]}
  - {id: recover, in: [first], out: [recovering], permissive: ["failed:first"]}
  - {id: resume, in: [recovering], out: [second], inhibitive: ["failed:first"]}
  - {id: finish, in: [second], out: [done]}
)");
  const std::string cell = cell_name();
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: timer, plugin: timer, mode: process}\nlimits: {heartbeat_s: 1.0}\n"
                 "autostart: true\n");
  const pid_t supervisor = start_cell(dir);
  ASSERT_GT(supervisor, 0);
  auto running = wait_for_status(cell, dir, [](const nlohmann::json& s) { return s["marking"]["first"] == 1; });
  ASSERT_EQ(running["marking"]["first"], 1) << running.dump();
  const pid_t device = running["devices"][0]["pid"];
  ASSERT_NE(device, supervisor);
  ASSERT_EQ(kill(device, SIGKILL), 0);

  auto alarmed = wait_for_status(cell, dir, [](const nlohmann::json& s) {
    return s["marking"]["recovering"] == 1 && s["devices"][0]["state"] == "attached" && s["devices"][0]["pid"] != 0;
  });
  EXPECT_EQ(alarmed["marking"]["recovering"], 1) << alarmed.dump();
  ASSERT_EQ(alarmed["alarms"].size(), 1U) << alarmed.dump();
  EXPECT_EQ(alarmed["alarms"][0]["name"], "failed:first");
  EXPECT_NE(alarmed["alarms"][0]["message"].get<std::string>().find("device timer lost: process "), std::string::npos)
      << alarmed.dump();
  EXPECT_NE(alarmed["devices"][0]["pid"], device) << "a new device process re-attached";

  ASSERT_EQ(run_cellnet("ack " + cell + " failed:first", dir).exit_code, 0);
  auto finished = wait_for_status(cell, dir, [](const nlohmann::json& s) { return s["marking"]["done"] == 1; });
  EXPECT_EQ(finished["marking"]["done"], 1) << finished.dump();
  kill(supervisor, SIGTERM);
  int status = 0;
  waitpid(supervisor, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string log = read_all(dir / "run.log");
  EXPECT_NE(log.find("device timer lost"), std::string::npos) << log;
  EXPECT_NE(log.find("commands: timer 2,"), std::string::npos) << "the killed command was not sent again\n" << log;
}

TEST(CliRunProcess, DeviceCommandForACellThatDoesNotRunExitsFive) {
  const auto r = run_cellnet("device --cell nosuch" + std::to_string(getpid()) + " --name timer", scratch_dir());
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_NE(r.err.find("no running cell named"), std::string::npos) << r.err;
}

/// A cell whose scripted arm reports its GRASPs as `summary.parts_delivered` (contract C3); `mode` in_process or process.
std::string write_summary_cell(const std::filesystem::path& dir, const std::string& mode, const std::string& fail) {
  write_file(dir, "net.yaml", R"(net: summary
places:
  - {id: idle, tokens: 1}
  - id: first
    action: {device: arm, command: GRASP}
  - id: second
    action: {device: arm, command: GRASP}
  - id: third
    action: {device: arm, command: GRASP}
  - id: parked
    action: {device: arm, command: PARK}
  - done
transitions:
  - {id: go, in: [idle], out: [first], permissive: [start]}
  - {id: next, in: [first], out: [second]}
  - {id: again, in: [second], out: [third]}
  - {id: park, in: [third], out: [parked]}
  - {id: finish, in: [parked], out: [done]}
)");
  const std::string cell = cell_name();
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: arm, plugin: scripted, mode: " + mode +
                 ", params: {duration: 0.05, " + fail + "summary.GRASP: parts_delivered}}\nautostart: true\n");
  return cell;
}

TEST(CliRunSummary, UntilIdlePrintsWhatTheDevicesReport) {
  const auto dir = scratch_dir();
  write_summary_cell(dir, "in_process", "");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto at = r.out.find("summary: 3 parts delivered (");
  ASSERT_NE(at, std::string::npos) << r.out;
  // Three GRASPs of 0.05 s each: a part about every 0.05 s of the cell clock (generous for a loaded machine).
  const double each = std::stod(r.out.substr(at + 28));
  EXPECT_GT(each, 0.04) << r.out;
  EXPECT_LT(each, 5.0) << r.out;
  EXPECT_NE(r.out.find(" s each on the cell clock; device arm)"), std::string::npos) << r.out;
}

TEST(CliRunSummary, StatusShowsTheReportsOfAProcessDeviceAndTheExitSummaryKeepsTheLastValue) {
  const auto dir = scratch_dir();
  // The second GRASP fails and is not counted; the net has no failed:second branch, so it stays in `second`.
  const std::string cell = write_summary_cell(dir, "process", "fail.GRASP: 2, ");
  const pid_t supervisor = start_cell(dir);
  ASSERT_GT(supervisor, 0);
  // The alarm is compared by name and message: `status --json` gives each alarm more keys (`handled`).
  const auto failed_second = [](const nlohmann::json& s) {
    return s.contains("alarms") && s["alarms"].size() == 1 && s["alarms"][0]["name"] == "failed:second" &&
           s["alarms"][0]["message"] == "scripted failure";
  };
  auto status = wait_for_status(cell, dir, [&](const nlohmann::json& s) {
    return s.contains("reports") && !s["reports"].empty() && s["marking"]["second"] == 1 && failed_second(s);
  });
  ASSERT_TRUE(failed_second(status)) << status.dump();
  ASSERT_EQ(status["reports"].size(), 1U) << status.dump();
  EXPECT_EQ(status["reports"][0]["device"], "arm");
  EXPECT_EQ(status["reports"][0]["name"], "parts_delivered");
  EXPECT_EQ(status["reports"][0]["value"], 1.0) << "the failed GRASP is not a delivered part";
  ASSERT_TRUE(status["reports"][0]["each_s"].is_number()) << status.dump();
  bool named = false;
  for (const auto& s : status["samples"]) named = named || (s["name"] == "summary.parts_delivered" && s["device"] == "arm");
  EXPECT_TRUE(named) << status.dump();
  // The sample is in the trace ring too, as a tracer sees it: a read-only mapping of the segment.
  auto segment = ipc::CellSegment::attach(ipc::segment_name(cell), ipc::SegmentAccess::READ_ONLY);
  ASSERT_TRUE(segment.ok()) << segment.error().message;
  ipc::CellTraceReader reader(segment.value().layout().trace, ipc::CellTraceReader::Start::OLDEST_ALIVE);
  ipc::TraceEvent event;
  bool traced = false;
  while (reader.try_read(event) == ipc::TraceReadStatus::OK) {
    traced = traced || (event.kind == static_cast<std::uint32_t>(runtime::TraceKind::SAMPLE) && event.values[1] == 1 &&
                        std::bit_cast<double>(event.values[2]) == 1.0);
  }
  EXPECT_TRUE(traced) << "a SAMPLE event with the value 1";
  kill(supervisor, SIGTERM);
  int wstatus = 0;
  waitpid(supervisor, &wstatus, 0);
  const std::string log = read_all(dir / "run.log");
  EXPECT_NE(log.find("summary: 1 parts delivered ("), std::string::npos) << log;
}

}  // namespace
}  // namespace cellnet::test

namespace cellnet::test {
namespace {

TEST(ConfigExamples, EveryConfigurationAndItsNetLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("configs"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    auto config = runtime::load_cell_config(entry.path().string());
    ASSERT_TRUE(config.ok()) << config.diagnostics.to_string();
    auto net = net::load_net(config.config->net);
    EXPECT_TRUE(net.ok()) << net.diagnostics.to_string();
  }
  EXPECT_GT(count, 0);
}

TEST(ConfigExamples, Fig02bRunsToItsEndWithScriptedDevicesAndTheTimer) {
  const auto r = run_cellnet("run " + source_path("configs/fig02b-scripted.yaml") + " --until-idle --set cell=" +
                                 cell_name(),
                             scratch_dir());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("5 firings, commands: arm 1, timer 1, alarms: 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: finished"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace cellnet::test
