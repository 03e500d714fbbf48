// SPDX-License-Identifier: Apache-2.0
// Journal and resume, driven through build/bin/cellnet as a user does: a supervisor that stops beating stops
// its devices; device processes outlive a SIGKILLed supervisor and serve the resumed one; every resume
// restores exactly the journaled marking and each command runs once; a damaged journal is refused, or resumed
// from its last intact record on request.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/sim/world.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// A multi-step task over three scripted devices and the timer, with a parallel step: nine commands.
const char* const RELAY_NET = R"(net: relay
places:
  - {id: idle, tokens: 1}
  - {id: pick, action: {device: arm, command: PICK}}
  - {id: grip, action: {device: hand, command: CLOSE}}
  - {id: lift, action: {device: arm, command: LIFT}}
  - {id: carry, action: {device: mobile, command: GO}}
  - {id: arm_home, action: {device: arm, command: HOME}}
  - {id: settle, action: {device: timer, command: wait, params: {interval: 0.2}}}
  - {id: release, action: {device: hand, command: OPEN}}
  - {id: back, action: {device: mobile, command: RETURN}}
  - {id: report, action: {device: arm, command: REPORT}}
  - done
transitions:
  - {id: begin, in: [idle], out: [pick], permissive: [start]}
  - {id: picked, in: [pick], out: [grip]}
  - {id: gripped, in: [grip], out: [lift]}
  - {id: lifted, in: [lift], out: [carry, arm_home]}
  - {id: arrived, in: [carry, arm_home], out: [settle]}
  - {id: settled, in: [settle], out: [release]}
  - {id: released, in: [release], out: [back]}
  - {id: returned, in: [back], out: [report]}
  - {id: reported, in: [report], out: [done]}
)";

const std::set<std::string> RELAY_COMMANDS = {"PICK", "CLOSE", "LIFT",   "GO",
                                              "HOME", "OPEN",  "RETURN", "REPORT"};

std::string unique_cell(const std::string& tag) {
  return "t" + std::to_string(getpid()) + tag;
}

/// Writes the relay cell: every device in its own process, a journal, and a heartbeat limit long enough that
/// a supervisor resumed at once finds its devices still moving.
std::string write_relay_cell(const std::filesystem::path& dir, const std::string& cell, double heartbeat_s,
                             const std::string& duration) {
  write_file(dir, "net.yaml", RELAY_NET);
  const std::string scripted =
      "plugin: scripted, mode: process, params: {duration: " + duration + ", log_commands: true}";
  write_file(
      dir, "cell.yaml",
      "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
          "/lib]\ndevices:\n  - {name: arm, " + scripted + "}\n  - {name: hand, " + scripted +
          "}\n  - {name: mobile, " + scripted + "}\n  - {name: timer, plugin: timer, mode: process}\n" +
          "journal: cell.journal\njournal_sync: every\nlimits: {heartbeat_s: " + std::to_string(heartbeat_s) +
          "}\nautostart: true\n");
  return cell;
}

/// Starts `cellnet ARGS...` in dir, stdout to `log`, stderr appended to dir/devices.err, which the device
/// processes inherit from the first supervisor and keep writing to after it is gone.
pid_t start_cellnet(const std::filesystem::path& dir, const std::vector<std::string>& args,
                    const std::string& log) {
  const std::string binary = std::string(CELLNET_BINARY_DIR) + "/bin/cellnet";
  const pid_t child = fork();
  if (child == 0) {
    ::chdir(dir.c_str());
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open("devices.err", O_WRONLY | O_CREAT | O_APPEND, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv{const_cast<char*>(binary.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return child;
}

/// Waits up to `limit` for `pred`; true when it held.
template <typename Pred>
bool wait_until(Pred pred, std::chrono::milliseconds limit = std::chrono::seconds(20)) {
  const auto deadline = Clock::now() + limit;
  while (Clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

/// The exit status of child, if it has ended (reaped here once, remembered for every later question).
std::optional<int> exited(pid_t child) {
  static std::map<pid_t, int> reaped;
  if (const auto it = reaped.find(child); it != reaped.end()) return it->second;
  int status = 0;
  if (waitpid(child, &status, WNOHANG) != child) return std::nullopt;
  return reaped[child] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The marked places after the journal's last intact record, computed here from the records themselves (the
/// journal's documented format), independently of the reader that `cellnet run --resume` uses.
std::string journaled_marking(const std::filesystem::path& journal) {
  std::map<std::string, std::uint64_t> tokens;
  std::istringstream lines(read_all(journal));
  for (std::string line; std::getline(lines, line);) {
    if (line.size() < 10) break;
    const json record = json::parse(line.substr(9), nullptr, false);
    if (record.is_discarded()) break;
    if (record.contains("tokens")) {
      for (const auto& [place, n] : record["tokens"].items()) tokens[place] = n.get<std::uint64_t>();
    }
  }
  std::vector<std::string> marked;
  for (const auto& [place, n] : tokens) {
    if (n > 0) marked.push_back(place);
  }
  return std::accumulate(
      marked.begin(), marked.end(), std::string(),
      [](const std::string& a, const std::string& b) { return a.empty() ? b : a + " " + b; });
}

/// The marking a resumed supervisor logged as restored, sorted the same way.
std::string restored_marking(const std::string& log) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex("firings, marking: ([^,]*), running commands"))) return "?";
  std::istringstream words(m[1].str());
  std::set<std::string> marked;
  for (std::string w; words >> w;) {
    if (w != "(empty)") marked.insert(w);
  }
  std::string out;
  for (const auto& w : marked) out += (out.empty() ? "" : " ") + w;
  return out;
}

/// Commands each device started, from the `log_commands` lines: command seq -> how often.
std::map<std::string, int> started_commands(const std::string& devices_err) {
  std::map<std::string, int> started;
  const std::regex line("starts ([A-Z]+) \\(command ([0-9]+),");
  for (auto it = std::sregex_iterator(devices_err.begin(), devices_err.end(), line);
       it != std::sregex_iterator(); ++it) {
    ++started[(*it)[1].str() + "#" + (*it)[2].str()];
  }
  return started;
}

/// Kills a kill test makes in all: CELLNET_KILL_POINTS (tools/kill_resume.sh sets 100), else `fallback`.
int kill_points(int fallback) {
  const char* text = std::getenv("CELLNET_KILL_POINTS");
  return text ? std::max(1, std::atoi(text)) : fallback;
}

#ifdef CELLNET_SANITIZED
constexpr int CARRYING_KILLS = 3;
#else
// About 3 s a kill: the default run makes a few; the soak tests and tools/kill_resume.sh make 100.
constexpr int CARRYING_KILLS = 6;
#endif

/// What a run under random kills came to.
struct KillRun {
  int kills = 0;
  std::optional<int> final_status;
  std::string last_log;  ///< the last supervisor's log
};

/// Runs `cellnet run cell.yaml --until-idle` in dir (its journal `cell.journal`) and SIGKILLs the supervisor
/// at up to `kills_wanted` random points (each 0 to max_delay_ms after the last start), resuming each time
/// and checking that every resume restored exactly the journaled marking, until the task completes.
KillRun run_with_kills(const std::filesystem::path& dir, const std::string& cell, int kills_wanted,
                       std::mt19937& random, int max_delay_ms, std::chrono::seconds finish_limit) {
  KillRun result;
  pid_t supervisor = start_cellnet(dir, {"run", "cell.yaml", "--until-idle"}, "run0.log");
  // The first kill comes once the journal holds its first record, so there is something to resume.
  EXPECT_TRUE(wait_until([&] {
    const std::string text = read_all(dir / "cell.journal");
    return !text.empty() && text.back() == '\n';
  })) << "no journal";
  for (int run = 1;; ++run) {
    if (result.kills < kills_wanted) {
      const int delay_ms = std::uniform_int_distribution<int>(0, max_delay_ms)(random);
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    }
    if (auto status = exited(supervisor)) {
      result.final_status = status;
      break;
    }
    if (result.kills >= kills_wanted) {
      wait_until([&] { return (result.final_status = exited(supervisor)).has_value(); }, finish_limit);
      break;
    }
    kill(supervisor, SIGKILL);
    waitpid(supervisor, nullptr, 0);
    ++result.kills;
    const std::string expected = journaled_marking(dir / "cell.journal");
    const std::string log = "run" + std::to_string(run) + ".log";
    supervisor = start_cellnet(dir, {"run", "cell.yaml", "--until-idle", "--resume"}, log);
    const bool resumed = wait_until([&] {
      return read_all(dir / log).find("running commands:") != std::string::npos ||
             exited(supervisor).has_value();
    });
    EXPECT_TRUE(resumed) << read_all(dir / log) << read_all(dir / "devices.err");
    EXPECT_EQ(restored_marking(read_all(dir / log)), expected)
        << "resume " << run << " did not restore the journaled marking\n"
        << read_all(dir / log);
  }
  if (!result.final_status) {
    kill(supervisor, SIGKILL);
    waitpid(supervisor, nullptr, 0);
  }
  // Device processes wait for a supervisor to take the cell over while its segment is there: once it is
  // gone they leave, so no test leaves them behind (a failed run keeps it).
  ipc::CellSegment::remove(ipc::segment_name(cell));
  for (int run = 0; std::filesystem::exists(dir / ("run" + std::to_string(run) + ".log")); ++run) {
    result.last_log = read_all(dir / ("run" + std::to_string(run) + ".log"));
  }
  return result;
}

/// Kills the supervisor of one relay task run at random points, resuming each time, until it completes.
/// Returns the kills made; checks every resume's marking and, at the end, that each command ran once.
int run_relay_with_kills(const std::filesystem::path& dir, const std::string& cell, int kills_wanted,
                         std::mt19937& random) {
  write_relay_cell(dir, cell, 5.0, "0.25");
  const KillRun run = run_with_kills(dir, cell, kills_wanted, random, 900, std::chrono::seconds(60));
  EXPECT_EQ(run.final_status, 0) << read_all(dir / "devices.err");
  // The summary counts commands across every resume, from the journal.
  EXPECT_NE(run.last_log.find("commands: arm 4, hand 2, mobile 2, timer 1, alarms: 0"), std::string::npos)
      << run.last_log;
  EXPECT_NE(run.last_log.find("final marking: done"), std::string::npos) << run.last_log;
  const auto started = started_commands(read_all(dir / "devices.err"));
  std::set<std::string> names;
  for (const auto& [command, count] : started) {
    EXPECT_EQ(count, 1) << command << " was started " << count << " times\n" << read_all(dir / "devices.err");
    names.insert(command.substr(0, command.find('#')));
  }
  EXPECT_EQ(names, RELAY_COMMANDS) << read_all(dir / "devices.err");
  EXPECT_EQ(started.size(), RELAY_COMMANDS.size()) << "each command of the task was started once";
  return run.kills;
}

/// One task run under kills: makes at most `kills_wanted` of them in `dir` on cell `cell`, checks the
/// outcome, and returns the kills it made.
using TaskUnderKills = std::function<int(const std::filesystem::path& dir, const std::string& cell,
                                         int kills_wanted, std::mt19937& random)>;

/// Runs task after task, each on a fresh cell, until CELLNET_KILL_POINTS kills in all (a task may complete
/// before it has had all the kills still wanted).
void kill_across_task_runs(const std::string& prefix, int default_kills, const TaskUnderKills& task_run) {
  const int wanted = kill_points(default_kills);
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  std::mt19937 random(seed);
  SCOPED_TRACE("seed " + std::to_string(seed));
  int kills = 0;
  const auto scratch = scratch_dir();
  for (int task = 0; kills < wanted && task < 4 * wanted + 4; ++task) {
    const auto dir = scratch / ("task" + std::to_string(task));
    std::filesystem::create_directories(dir);
    kills += task_run(dir, unique_cell(prefix + std::to_string(task)), wanted - kills, random);
    if (::testing::Test::HasFailure()) break;
    if (wanted > 10) std::fprintf(stderr, "task %d done: %d of %d kills\n", task, kills, wanted);
  }
  EXPECT_EQ(kills, wanted);
}

TEST(CliResume, KilledSupervisorIsResumedAtRandomPointsAndEveryCommandRunsOnce) {
  // CELLNET_KILL_POINTS=100 (tools/kill_resume.sh) makes this one of the long tests of issue 7.
  kill_across_task_runs("kr", 3, run_relay_with_kills);
}

/// One task run of configs/carrying-sim-process.yaml (three parts) under kills: every part is delivered once.
int run_carrying_with_kills(const std::filesystem::path& dir, const std::string& cell, int kills_wanted,
                            std::mt19937& random) {
  std::string config = read_all(source_path("configs/carrying-sim-process.yaml"));
  config.replace(config.find("../nets/"), 8, source_path("nets/"));
  config.replace(config.find("cell: carrying-process"), std::strlen("cell: carrying-process"),
                 "cell: " + cell + "\njournal: cell.journal");
  // What this test checks is the resume, not how fast a loaded machine starts the next supervisor: a busy
  // machine (another build beside it, the sanitizers) can take over a second to, and on the shipped 1 s
  // heartbeat the devices would rightly stop their motion meanwhile. A longer heartbeat keeps them going, a
  // slower cell clock keeps the net's timeouts from counting the outage as the devices' slowness.
  config.replace(config.find("time_scale: 10"), std::strlen("time_scale: 10"), "time_scale: 5");
  config.replace(config.find("heartbeat_s: 1.0"), std::strlen("heartbeat_s: 1.0"), "heartbeat_s: 3.0");
  write_file(dir, "cell.yaml", config);
  const KillRun run = run_with_kills(dir, cell, kills_wanted, random, 4000, std::chrono::seconds(120));
  EXPECT_EQ(run.final_status, 0) << run.last_log << read_all(dir / "devices.err");
  EXPECT_NE(run.last_log.find("final marking: arm_idle mobile_idle avoidance_idle"), std::string::npos)
      << run.last_log;
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  EXPECT_TRUE(world.attached()) << error;
  if (world.attached()) {
    const auto state = world.snapshot();
    EXPECT_EQ(state.delivered, 3U);
    for (std::uint32_t i = 0; i < state.part_count; ++i)
      EXPECT_EQ(state.parts[i].state, sim::PartState::DELIVERED);
  }
  // Once each: the mobile robot unloaded three times in all, across every supervisor.
  const std::string devices = read_all(dir / "devices.err");
  std::size_t unloads = 0;
  for (auto at = devices.find("part unloaded at the depository"); at != std::string::npos;
       at = devices.find("part unloaded at the depository", at + 1)) {
    ++unloads;
  }
  EXPECT_EQ(unloads, 3U) << devices;
  sim::remove_world(cell);
  return run.kills;
}

TEST(CliResume, KilledSupervisorOfTheCarryingCellResumesAndEveryPartIsDeliveredOnce) {
  // Issue 7's crash test on configs/carrying-sim-process.yaml (every device in its own process, the real
  // vision, arm and mobile plugins); CELLNET_KILL_POINTS=100 (tools/kill_resume.sh) is the long run.
  kill_across_task_runs("krcarry", CARRYING_KILLS, run_carrying_with_kills);
}

// The long runs of both kill tests (`tools/test.sh --soak`, ctest label soak).
TEST(SoakCliResume, HundredKillsOfTheRelayCellRunEveryCommandOnce) {
  kill_across_task_runs("ksr", 100, run_relay_with_kills);
}

TEST(SoakCliResume, HundredKillsOfTheCarryingCellDeliverEveryPartOnce) {
  kill_across_task_runs("kscarry", 100, run_carrying_with_kills);
}

TEST(CliResume, ACellReloadedOnLineResumesTheReloadedNet) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell("reloadres");
  const std::string before = R"(net: before
places:
  - {id: idle, tokens: 1}
  - {id: busy, action: {device: timer, command: wait, params: {interval: 60}}}
  - done
transitions:
  - {id: go, in: [idle], out: [busy], permissive: [start]}
  - {id: end, in: [busy], out: [done]}
)";
  // The reloaded net adds a marked place and renames the transition the running command ends in.
  const std::string after = R"(net: after
places:
  - {id: idle, tokens: 1}
  - {id: busy, action: {device: timer, command: wait, params: {interval: 60}}}
  - done
  - {id: spare, tokens: 1}
transitions:
  - {id: go, in: [idle], out: [busy], permissive: [start]}
  - {id: finish, in: [busy, spare], out: [done]}
)";
  write_file(dir, "net.yaml", before);
  write_file(dir, "after.yaml", after);
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\njournal: cell.journal\nplugin_dirs: [" +
                 std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: timer, plugin: timer, mode: process}\n"
                 "limits: {heartbeat_s: 5}\n");
  pid_t supervisor = start_cellnet(dir, {"run", "cell.yaml"}, "run0.log");
  ASSERT_TRUE(wait_until([&] { return run_cellnet("status " + cell, dir).exit_code == 0; }))
      << read_all(dir / "run0.log");
  const auto reload = run_cellnet("reload " + cell + " after.yaml --force", dir);
  ASSERT_EQ(reload.exit_code, 0) << reload.out << reload.err;
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  // Killed once the journal has the command busy's action sent (its record comes after the firing that marks
  // busy): the resumed supervisor is then to find one command running.
  ASSERT_TRUE(wait_until([&] {
    return read_all(dir / "cell.journal").find("\"kind\":\"command\"") != std::string::npos;
  })) << read_all(dir / "cell.journal");
  EXPECT_TRUE(std::filesystem::exists(dir / "cell.journal.old")) << "the first net's journal is kept";
  kill(supervisor, SIGKILL);
  waitpid(supervisor, nullptr, 0);
  supervisor = start_cellnet(dir, {"run", "cell.yaml", "--resume"}, "run1.log");
  ASSERT_TRUE(wait_until([&] {
    return read_all(dir / "run1.log").find("running commands:") != std::string::npos;
  })) << read_all(dir / "run1.log");
  const std::string log = read_all(dir / "run1.log");
  EXPECT_NE(log.find("the one the journal was written for (reloaded on-line)"), std::string::npos) << log;
  EXPECT_EQ(restored_marking(log), "busy spare") << log;
  EXPECT_NE(log.find("running commands: 1"), std::string::npos) << log;
  json status;
  ASSERT_TRUE(wait_until([&] {
    const auto r = run_cellnet("status " + cell + " --json", dir);
    if (r.exit_code == 0) status = json::parse(r.out);
    return r.exit_code == 0;
  }));
  EXPECT_EQ(status["net"]["name"], "after") << status.dump();
  // The command the old net sent still ends in the new net's transition.
  const auto why = run_cellnet("why " + cell + " finish --json", dir);
  EXPECT_NE(why.out.find("waiting_command"), std::string::npos) << why.out << why.err;
  kill(supervisor, SIGTERM);
  std::optional<int> code;
  EXPECT_TRUE(wait_until([&] { return (code = exited(supervisor)).has_value(); }));
  EXPECT_EQ(code, 0) << read_all(dir / "run1.log");
  ipc::CellSegment::remove(ipc::segment_name(cell));
}

TEST(CliResume, DeviceProcessOutlivesAKilledSupervisorAndServesTheResumedOne) {
  const auto dir = scratch_dir();
  const std::string cell = write_relay_cell(dir, unique_cell("outlive"), 5.0, "1.0");
  pid_t supervisor = start_cellnet(dir, {"run", "cell.yaml", "--until-idle"}, "run0.log");
  ASSERT_TRUE(wait_until([&] {
    return read_all(dir / "devices.err").find("starts PICK") != std::string::npos;
  })) << read_all(dir / "run0.log")
      << read_all(dir / "devices.err");
  // The arm's process, from the log (a `cellnet status` here would let PICK end first on a slow machine).
  std::smatch arm;
  std::string first_log;
  ASSERT_TRUE(wait_until([&] {
    first_log = read_all(dir / "run0.log");
    return std::regex_search(first_log, arm, std::regex("device arm started as process ([0-9]+)"));
  })) << first_log;
  const int arm_pid = std::stoi(arm[1].str());
  kill(supervisor, SIGKILL);
  waitpid(supervisor, nullptr, 0);
  // PICK (1 s) ends while no supervisor runs: the device keeps the outcome for the resumed one.
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));
  supervisor = start_cellnet(dir, {"run", "cell.yaml", "--until-idle", "--resume"}, "run1.log");
  // On a very slow machine PICK may still be running when the resumed supervisor asks: it is waited for then.
  ASSERT_TRUE(wait_until([&] {
    const std::string log = read_all(dir / "run1.log");
    return log.find("finished command 1 meanwhile") != std::string::npos ||
           log.find("is still running command 1") != std::string::npos;
  })) << read_all(dir / "run1.log")
      << read_all(dir / "devices.err");
  const json after = json::parse(run_cellnet("status " + cell + " --json", dir).out);
  EXPECT_EQ(after["devices"][0]["pid"], arm_pid) << "the arm's process is the same one";
  const std::string log = read_all(dir / "run1.log");
  EXPECT_NE(log.find("device arm (process " + std::to_string(arm_pid) + ") outlived the supervisor"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("took over segment"), std::string::npos) << log;
  std::optional<int> status;
  ASSERT_TRUE(
      wait_until([&] { return (status = exited(supervisor)).has_value(); }, std::chrono::seconds(60)));
  EXPECT_EQ(status, 0) << read_all(dir / "run1.log");
  EXPECT_NE(read_all(dir / "run1.log").find("commands: arm 4, hand 2, mobile 2, timer 1, alarms: 0"),
            std::string::npos)
      << read_all(dir / "run1.log");
  EXPECT_EQ(started_commands(read_all(dir / "devices.err")).size(), RELAY_COMMANDS.size());
}

TEST(CliResume, SilentSupervisorStopsItsDeviceProcesses) {
  const auto dir = scratch_dir();
  write_file(dir, "net.yaml", R"(net: long_move
places:
  - {id: idle, tokens: 1}
  - {id: move, action: {device: arm, command: MOVE}}
  - stopped
  - done
transitions:
  - {id: go, in: [idle], out: [move], permissive: [start]}
  - {id: moved, in: [move], out: [done]}
  - {id: halted, in: [move], out: [stopped], permissive: ["failed:move"]}
)");
  const std::string cell = unique_cell("silent");
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: arm, plugin: scripted, mode: process, params: {duration: 60, "
                 "log_commands: true}}\nlimits: {heartbeat_s: 1.0}\nautostart: true\n");
  const pid_t supervisor = start_cellnet(dir, {"run", "cell.yaml"}, "run.log");
  ASSERT_TRUE(wait_until([&] {
    return read_all(dir / "devices.err").find("starts MOVE") != std::string::npos;
  })) << read_all(dir / "run.log")
      << read_all(dir / "devices.err");
  // A hung supervisor still holds its liveness lock: only its missing heartbeat tells the device.
  ASSERT_EQ(kill(supervisor, SIGSTOP), 0);
  const bool stopped = wait_until(
      [&] { return read_all(dir / "devices.err").find("supervisor silent for") != std::string::npos; },
      std::chrono::seconds(15));
  ASSERT_EQ(kill(supervisor, SIGCONT), 0);
  EXPECT_TRUE(stopped) << read_all(dir / "devices.err");
  EXPECT_NE(read_all(dir / "devices.err").find("(limit 1000 ms): stopping its motion"), std::string::npos);
  // The stopped move failed; the net's failed:move branch takes the token.
  json status;
  wait_until([&] {
    const auto r = run_cellnet("status " + cell + " --json", dir);
    if (r.exit_code == 0) status = json::parse(r.out);
    return r.exit_code == 0 && status["marking"]["stopped"] == 1;
  });
  EXPECT_EQ(status["marking"]["stopped"], 1) << status.dump();
  ASSERT_EQ(status["alarms"].size(), 1U) << status.dump();
  EXPECT_EQ(status["alarms"][0]["name"], "failed:move") << status.dump();
  EXPECT_EQ(status["alarms"][0]["message"], "stopped") << "what the device said when it stopped the move";
  kill(supervisor, SIGTERM);
  int wstatus = 0;
  waitpid(supervisor, &wstatus, 0);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << read_all(dir / "run.log");
}

/// A finished run of the relay task with in-process devices, its journal left behind.
class DamagedJournalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir();
    cell_ = unique_cell(std::string("dj") + ::testing::UnitTest::GetInstance()->current_test_info()->name())
                .substr(0, 40);
    write_relay_cell(dir_, cell_, 5.0, "0.02");
    std::string text = read_all(dir_ / "cell.yaml");
    for (auto at = text.find(", mode: process"); at != std::string::npos; at = text.find(", mode: process")) {
      text.erase(at, 15);
    }
    write_file(dir_, "cell.yaml", text);
    const auto r = run_cellnet("run cell.yaml --until-idle", dir_);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    journal_ = read_all(dir_ / "cell.journal");
    std::istringstream lines(journal_);
    for (std::string line; std::getline(lines, line);) lines_.push_back(line);
    ASSERT_GT(lines_.size(), 10U);
  }
  std::filesystem::path dir_;
  std::string cell_;
  std::string journal_;
  std::vector<std::string> lines_;
};

TEST_F(DamagedJournalCli, TruncatedJournalIsRefusedWithFileAndRecordAndKeptAsItWas) {
  write_file(dir_, "cell.journal", journal_.substr(0, journal_.size() - 5));
  const auto r = run_cellnet("run cell.yaml --until-idle --resume", dir_);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const std::string record = std::to_string(lines_.size() - 1);
  EXPECT_NE(r.err.find("cell.journal:" + std::to_string(lines_.size()) + ": journal record " + record +
                       " is truncated"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("refusing to resume from a damaged journal"), std::string::npos) << r.err;
  EXPECT_EQ(read_all(dir_ / "cell.journal"), journal_.substr(0, journal_.size() - 5))
      << "a refusal changes nothing";
}

TEST_F(DamagedJournalCli, FlippedByteIsRefusedAndResumeIntactGoesOnFromTheRecordBefore) {
  const std::size_t victim = lines_.size() / 2;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < victim; ++i) offset += lines_[i].size() + 1;
  std::string damaged = journal_;
  damaged[offset + 12] ^= 0x04;
  write_file(dir_, "cell.journal", damaged);
  const auto refused = run_cellnet("run cell.yaml --until-idle --resume", dir_);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("journal record " + std::to_string(victim) + " is damaged"), std::string::npos)
      << refused.err;

  std::string intact;
  for (std::size_t i = 0; i < victim; ++i) intact += lines_[i] + "\n";
  write_file(dir_, "intact.journal", intact);
  const std::string expected = journaled_marking(dir_ / "intact.journal");
  const auto resumed = run_cellnet("run cell.yaml --until-idle --resume --resume-intact", dir_);
  // In-process devices died with the supervisor: a restored running command fails, which this net does not
  // handle (exit 3); a resume between commands runs to the end (exit 0). Either way, the marking is the
  // journal's.
  EXPECT_TRUE(resumed.exit_code == 0 || resumed.exit_code == 3) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("resuming from record " + std::to_string(victim - 1) + ", the last intact one"),
            std::string::npos)
      << resumed.out;
  EXPECT_EQ(restored_marking(resumed.out), expected) << resumed.out;
  EXPECT_EQ(read_all(dir_ / "cell.journal.damaged"), damaged)
      << "the damaged journal is kept for a post-mortem";
}

TEST(CliResume, ResumeWithoutAJournalIsRefused) {
  const auto dir = scratch_dir();
  write_file(
      dir, "net.yaml",
      "net: tiny\nplaces:\n  - {id: a, tokens: 1}\n  - b\ntransitions:\n  - {id: t, in: [a], out: [b]}\n");
  write_file(dir, "cell.yaml", "cell: " + unique_cell("nojournal") + "\nnet: net.yaml\ndevices: []\n");
  const auto r = run_cellnet("run cell.yaml --resume", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("--resume needs a journal"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cellnet::test
