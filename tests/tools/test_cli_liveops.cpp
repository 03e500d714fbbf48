// SPDX-License-Identifier: Apache-2.0
// Live operations against a running cell, driving build/bin/cellnet as a user does: forcing and release,
// `why` for each clause of the enabling rule, `status`, and hot reload (refusals, running actions, under load).
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "live_cell.hpp"
#include "run_command.hpp"

#ifndef CELLNET_RELOAD_COUNT
#define CELLNET_RELOAD_COUNT 60
#endif

namespace cellnet::test {
namespace {

using nlohmann::json;

/// Writes cell.yaml for `devices` (YAML list items) and the net `net_text` as net.yaml; returns the cell name.
std::string write_cell(const std::filesystem::path& dir, const std::string& net_text, const std::string& devices) {
  write_file(dir, "net.yaml", net_text);
  const std::string cell = unique_cell_name();
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n" + devices +
                 // Generous: a device thread starved by a loaded machine must not count as lost here.
                 "autostart: false\nlimits: {heartbeat_s: 5}\n");
  return cell;
}

/// One transition per clause of the enabling rule, each kept from firing by exactly that clause.
const char* const WHY_NET = R"(net: whynet
places:
  - {id: a, tokens: 1}
  - {id: b, tokens: 1}
  - empty
  - sink
  - {id: c, tokens: 1}
  - id: busy
    action: {device: timer, command: wait, params: {interval: 600}}
  - finished
  - {id: e, tokens: 1}
  - e_done
  - {id: h, tokens: 1}
  - h_done
transitions:
  - {id: from_empty, in: [empty], out: [sink]}
  - {id: into_full, in: [a], out: [b]}
  - {id: gated, in: [c], out: [busy], permissive: [go]}
  - {id: finish, in: [busy], out: [finished]}
  - {id: inhibited, in: [e], out: [e_done], inhibitive: ["place:b"]}
  - {id: held, in: [h], out: [h_done], permissive: [go2]}
)";

/// The clauses `cellnet why CELL T --json` gives.
json why(const std::string& cell, const std::string& transition, const std::filesystem::path& dir) {
  const auto r = run_cellnet("why " + cell + " " + transition + " --json", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? json::parse(r.out) : json::object();
}

std::string only_clause(const json& answer) {
  if (!answer.contains("clauses") || answer["clauses"].size() != 1) return "not one clause: " + answer.dump();
  return answer["clauses"][0]["clause"].get<std::string>() + " " + answer["clauses"][0]["subject"].get<std::string>();
}

class LiveCellTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (pid_ > 0) {
      EXPECT_EQ(stop_cell(pid_), 0) << read_all(dir_ / "run.log") << read_all(dir_ / "run.err");
    }
  }
  /// Starts the cell and waits for it to answer.
  void start(const std::string& net_text, const std::string& devices) {
    dir_ = scratch_dir();
    cell_ = write_cell(dir_, net_text, devices);
    pid_ = start_cell(dir_);
    ASSERT_GT(pid_, 0);
    const auto up = wait_for_status(cell_, dir_, [](const json& s) { return s.contains("marking"); });
    ASSERT_TRUE(up.contains("marking")) << read_all(dir_ / "run.err");
  }
  /// Stops the cell (it must exit 0) and returns its log, which it flushes on exit.
  std::string stop_and_log() {
    EXPECT_EQ(stop_cell(pid_), 0) << read_all(dir_ / "run.err");
    pid_ = -1;
    return read_all(dir_ / "run.log");
  }
  json status() {
    const auto r = run_cellnet("status " + cell_ + " --json", dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  }
  std::filesystem::path dir_;
  std::string cell_;
  pid_t pid_ = -1;
};

TEST_F(LiveCellTest, ADerivedSignalIsRefusedAsAnOperatorSignalAndFollowsItsInputs) {
  start("net: derived\nplaces: [{id: waiting, tokens: 1}, started]\n"
        "transitions: [{id: begin, in: [waiting], out: [started], permissive: [ready]}]\n"
        "derived:\n  ready: \"go and not hold\"\n",
        "  - {name: timer, plugin: timer}\n");
  const auto refused = run_cellnet("signal " + cell_ + " ready=1", dir_);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("signal 'ready' is derived (go and not hold)"), std::string::npos) << refused.err;
  EXPECT_EQ(status()["marking"]["waiting"], 1) << "the refused write fired nothing";
  ASSERT_EQ(run_cellnet("signal " + cell_ + " go=1", dir_).exit_code, 0);
  const auto after = wait_for_status(cell_, dir_, [](const json& s) { return s["marking"]["started"] == 1; });
  EXPECT_EQ(after["marking"]["started"], 1) << after.dump();
}

TEST_F(LiveCellTest, WhyNamesEachClauseOfTheEnablingRule) {
  start(WHY_NET, "  - {name: timer, plugin: timer}\n");
  EXPECT_EQ(only_clause(why(cell_, "from_empty", dir_)), "input_empty empty");
  EXPECT_EQ(only_clause(why(cell_, "into_full", dir_)), "output_full b");
  EXPECT_EQ(only_clause(why(cell_, "gated", dir_)), "permissive_false go");
  EXPECT_EQ(only_clause(why(cell_, "inhibited", dir_)), "inhibitive_true place:b");

  ASSERT_EQ(run_cellnet("signal " + cell_ + " go=1", dir_).exit_code, 0);
  wait_for_status(cell_, dir_, [](const json& s) { return s["marking"]["busy"] == 1; });
  const auto waiting = why(cell_, "finish", dir_);
  EXPECT_EQ(only_clause(waiting), "waiting_command busy");
  EXPECT_NE(waiting["clauses"][0]["text"].get<std::string>().find("wait on device 'timer'"), std::string::npos)
      << waiting.dump();

  ASSERT_EQ(run_cellnet("signal " + cell_ + " go2=0 --force", dir_).exit_code, 0);
  EXPECT_EQ(only_clause(why(cell_, "held", dir_)), "forced go2");

  const auto text = run_cellnet("why " + cell_ + " from_empty", dir_);
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_EQ(text.out, "from_empty cannot fire now:\n  input place 'empty' holds 0 of the 1 token(s) it needs\n");
}

TEST_F(LiveCellTest, WhyOfAnUnknownTransitionExitsOneWithDidYouMean) {
  start(WHY_NET, "  - {name: timer, plugin: timer}\n");
  const auto r = run_cellnet("why " + cell_ + " finsh", dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("has no transition 'finsh' (did you mean 'finish'?)"), std::string::npos) << r.err;
}

TEST_F(LiveCellTest, ForcedGateHoldsWritesBackUntilReleaseAndStatusShowsIt) {
  start(WHY_NET, "  - {name: timer, plugin: timer}\n");
  ASSERT_EQ(run_cellnet("signal " + cell_ + " go2=0 --force", dir_).exit_code, 0);
  const auto held = run_cellnet("signal " + cell_ + " go2=1", dir_);
  EXPECT_EQ(held.exit_code, 0);
  EXPECT_NE(held.out.find("held back"), std::string::npos) << held.out;
  // The write is held, not applied: the transition it gates stays blocked.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto forced = status();
  EXPECT_EQ(forced["marking"]["h"], 1) << forced.dump();
  EXPECT_EQ(forced["forces"], json::parse(R"([{"signal": "go2", "value": false, "held": true}])")) << forced.dump();
  const auto text = run_cellnet("status " + cell_, dir_);
  EXPECT_NE(text.out.find("forces: go2=0 (underneath 1)"), std::string::npos) << text.out;

  const auto released = run_cellnet("signal " + cell_ + " go2 --release", dir_);
  EXPECT_EQ(released.exit_code, 0) << released.err;
  EXPECT_NE(released.out.find("go2 released, now 1"), std::string::npos) << released.out;
  const auto after = wait_for_status(cell_, dir_, [](const json& s) { return s["marking"]["h_done"] == 1; });
  EXPECT_EQ(after["marking"]["h_done"], 1) << after.dump();
  EXPECT_EQ(after["forces"], json::array());
  EXPECT_EQ(run_cellnet("signal " + cell_ + " go2 --release", dir_).exit_code, 1) << "no force left to release";

  // Forcing true fires what it gates even though nobody set the signal.
  ASSERT_EQ(run_cellnet("signal " + cell_ + " go=1 --force", dir_).exit_code, 0);
  const auto fired = wait_for_status(cell_, dir_, [](const json& s) { return s["marking"]["busy"] == 1; });
  EXPECT_EQ(fired["marking"]["busy"], 1) << fired.dump();
  EXPECT_EQ(run_cellnet("signal " + cell_ + " nosuch=1 --force", dir_).exit_code, 1);
  EXPECT_EQ(run_cellnet("signal " + cell_ + " go=1 --force --release", dir_).exit_code, 2);
  const std::string log = stop_and_log();
  EXPECT_NE(log.find("FORCE go2 = 0"), std::string::npos) << log;
  EXPECT_NE(log.find("RELEASE go2 (now 1)"), std::string::npos) << log;
}

TEST_F(LiveCellTest, StatusJsonHasTheKeysScriptsRead) {
  start(WHY_NET, "  - {name: timer, plugin: timer}\n");
  ASSERT_EQ(run_cellnet("signal " + cell_ + " go=1", dir_).exit_code, 0);
  const auto s = wait_for_status(cell_, dir_, [](const json& j) { return !j["devices"][0]["command"].is_null(); });
  for (const char* key : {"cell", "net", "marking", "devices", "alarms", "forces", "uptime_s"}) {
    EXPECT_TRUE(s.contains(key)) << key << " missing in " << s.dump();
  }
  EXPECT_EQ(s["cell"], cell_);
  EXPECT_EQ(s["net"]["name"], "whynet");
  EXPECT_EQ(s["net"]["generation"], 0);
  EXPECT_EQ(s["net"]["hash"].get<std::string>().size(), 16U);
  EXPECT_NE(s["net"]["file"].get<std::string>().find("net.yaml"), std::string::npos);
  EXPECT_EQ(s["marking"]["busy"], 1);
  EXPECT_EQ(s["devices"][0]["name"], "timer");
  EXPECT_EQ(s["devices"][0]["state"], "attached");
  EXPECT_EQ(s["devices"][0]["command"]["place"], "busy");
  EXPECT_EQ(s["devices"][0]["command"]["command"], "wait");
  EXPECT_GT(s["uptime_s"].get<double>(), 0.0);
}

TEST(LiveCellMissing, EveryLiveCommandExitsFiveWhenNoCellRuns) {
  const auto dir = scratch_dir();
  const std::string cell = "nosuch" + std::to_string(getpid());
  write_file(dir, "net.yaml", WHY_NET);
  for (const std::string& args : {"status " + cell, "status " + cell + " --json", "why " + cell + " t",
                                 "signal " + cell + " go=1 --force", "signal " + cell + " go --release",
                                 "reload " + cell + " net.yaml"}) {
    const auto r = run_cellnet(args, dir);
    EXPECT_EQ(r.exit_code, 5) << args;
    EXPECT_NE(r.err.find("no running cell named '" + cell + "'"), std::string::npos) << args << ": " << r.err;
  }
}

/// An action runs 1 s of cell time in `first`; `next` takes its end status to `second`.
const char* const SLOW_NET = R"(net: slow
places:
  - {id: idle, tokens: 1}
  - id: first
    action: {device: timer, command: wait, params: {interval: INTERVAL}}
  - second
transitions:
  - {id: go, in: [idle], out: [first], permissive: [start]}
  - {id: next, in: [first], out: [second]}
)";

std::string slow_net(const std::string& interval) {
  std::string net = SLOW_NET;
  net.replace(net.find("INTERVAL"), 8, interval);
  return net;
}

TEST_F(LiveCellTest, ReloadRefusesANetThatWouldDropAMarkedPlaceAndKeepsTheOldOne) {
  start(slow_net("1"), "  - {name: timer, plugin: timer}\n  - {name: other, plugin: timer}\n");
  write_file(dir_, "no_idle.yaml", R"(net: no_idle
places: [{id: start_here, tokens: 1}, {id: first, action: {device: timer, command: wait}}, second]
transitions:
  - {id: go, in: [start_here], out: [first]}
  - {id: next, in: [first], out: [second]}
  - {id: back, in: [second], out: [start_here]}
)");
  const auto r = run_cellnet("reload " + cell_ + " no_idle.yaml", dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("place 'idle' holds 1 token(s) and the new net has no place 'idle'"), std::string::npos)
      << r.err;

  write_file(dir_, "invalid.yaml", "net: broken\nplaces: [idle]\ntransitions:\n  - {id: go, in: [idle], out: [nowhere]}\n");
  const auto invalid = run_cellnet("reload " + cell_ + " invalid.yaml", dir_);
  EXPECT_EQ(invalid.exit_code, 1);
  EXPECT_NE(invalid.err.find("invalid.yaml:4:"), std::string::npos) << "FILE:LINE:COL of the problem\n" << invalid.err;

  write_file(dir_, "robot.yaml", "net: robot\nplaces:\n  - {id: idle, tokens: 1}\n  - id: move\n    action: {device: "
                                 "robot, command: MOVE}\ntransitions:\n  - {id: go, in: [idle], out: [move]}\n"
                                 "  - {id: back, in: [move], out: [idle]}\n");
  const auto robot = run_cellnet("reload " + cell_ + " robot.yaml", dir_);
  EXPECT_EQ(robot.exit_code, 1);
  EXPECT_NE(robot.err.find("action names device 'robot', which cell"), std::string::npos) << robot.err;

  const auto s = status();
  EXPECT_EQ(s["net"]["name"], "slow");
  EXPECT_EQ(s["net"]["generation"], 0);
  EXPECT_EQ(s["marking"]["idle"], 1);
}

TEST_F(LiveCellTest, ReloadRefusesAReachableDeadlockUnlessForced) {
  start(slow_net("1"), "  - {name: timer, plugin: timer}\n");
  // `idle` is kept, but the new net stops for good once `go` fired.
  write_file(dir_, "dead.yaml", R"(net: dead
places: [{id: idle, tokens: 1}, stuck]
transitions: [{id: go, in: [idle], out: [stuck]}]
)");
  const auto refused = run_cellnet("reload " + cell_ + " dead.yaml", dir_);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("the new net can reach a deadlock: marking stuck, after go"), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  write_file(dir_, "contact.yaml", R"(net: contact
places: [{id: idle, tokens: 1}, {id: full, tokens: 1}]
transitions:
  - {id: go, in: [idle], out: [full]}
  - {id: drain, in: [full], out: [idle], permissive: [never]}
)");
  const auto contact = run_cellnet("reload " + cell_ + " contact.yaml", dir_);
  EXPECT_EQ(contact.exit_code, 1);
  EXPECT_NE(contact.err.find("contact situation"), std::string::npos) << contact.err;

  const auto forced = run_cellnet("reload " + cell_ + " dead.yaml --force --json", dir_);
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  const auto answer = json::parse(forced.out);
  EXPECT_EQ(answer["generation"], 1);
  EXPECT_EQ(answer["old"]["name"], "slow");
  EXPECT_EQ(answer["new"]["name"], "dead");
  ASSERT_EQ(answer["warnings"].size(), 1U);
  const auto s = wait_for_status(cell_, dir_, [](const json& j) { return j["marking"]["stuck"] == 1; });
  EXPECT_EQ(s["marking"]["stuck"], 1) << "the new net runs from the carried marking: " << s.dump();
  EXPECT_EQ(s["net"]["generation"], 1);
  const std::string log = stop_and_log();
  EXPECT_NE(log.find("RELOAD generation 1: net slow"), std::string::npos) << log;
}

TEST_F(LiveCellTest, RunningActionSurvivesAReloadAndItsEndFiresTheNewNetsTransition) {
  // A process device: it gets the command by name, so it needs nothing from the net that is swapped. The
  // action outlasts the three reloads (each a cellnet process that loads and analyses a net): at a load of 10 on
  // two cores, 5 s were not enough, so the action lasts far longer than the reloads ever take.
#ifdef CELLNET_SANITIZED
  const std::string interval = "45";
#else
  const std::string interval = "30";
#endif
  start(slow_net(interval), "  - {name: timer, plugin: timer, mode: process}\n  - {name: other, plugin: timer}\n");
  ASSERT_EQ(run_cellnet("signal " + cell_ + " start=1", dir_).exit_code, 0);
  const auto busy = wait_for_status(cell_, dir_, [](const json& s) { return s["marking"]["first"] == 1; });
  ASSERT_EQ(busy["marking"]["first"], 1);

  write_file(dir_, "unbound.yaml", R"(net: unbound
places: [{id: idle, tokens: 1}, first, second]
transitions:
  - {id: go, in: [idle], out: [first], permissive: [start]}
  - {id: next, in: [first], out: [second]}
  - {id: back, in: [second], out: [idle]}
)");
  const auto unbound = run_cellnet("reload " + cell_ + " unbound.yaml", dir_);
  EXPECT_EQ(unbound.exit_code, 1);
  EXPECT_NE(unbound.err.find("place 'first' runs command wait on device 'timer' and is no action place"),
            std::string::npos)
      << unbound.err;
  write_file(dir_, "other.yaml", R"(net: other
places:
  - {id: idle, tokens: 1}
  - {id: first, action: {device: other, command: wait, params: {interval: 1}}}
  - second
transitions:
  - {id: go, in: [idle], out: [first], permissive: [start]}
  - {id: next, in: [first], out: [second]}
  - {id: back, in: [second], out: [idle]}
)");
  const auto other = run_cellnet("reload " + cell_ + " other.yaml", dir_);
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("the new net binds it to device 'other'"), std::string::npos) << other.err;

  // The new net takes `first`'s end to `landed` by a transition of another name, then runs `again` on the
  // process device: a command of a place the device's old net never had.
  write_file(dir_, "renamed.yaml", R"(net: renamed
places:
  - {id: idle, tokens: 1}
  - {id: first, action: {device: timer, command: wait}}
  - second
  - landed
  - {id: again, action: {device: timer, command: wait, params: {interval: 0.05}}}
  - finished
transitions:
  - {id: go, in: [idle], out: [first], permissive: [start]}
  - {id: arrive, in: [first], out: [landed]}
  - {id: repeat, in: [landed], out: [again]}
  - {id: end, in: [again], out: [finished]}
  - {id: restart, in: [finished], out: [idle], permissive: [restart]}
  - {id: next, in: [second], out: [idle]}
)");
  const auto renamed = run_cellnet("reload " + cell_ + " renamed.yaml", dir_);
  ASSERT_EQ(renamed.exit_code, 0) << renamed.err;
  EXPECT_NE(renamed.out.find("reloaded slow"), std::string::npos) << renamed.out;
  const auto during = status();
  EXPECT_EQ(during["marking"]["first"], 1) << "the action is still running: " << during.dump();
  EXPECT_EQ(during["devices"][0]["command"]["place"], "first") << during.dump();
  const auto done = wait_for_status(cell_, dir_, [](const json& s) { return s["marking"]["finished"] == 1; });
  EXPECT_EQ(done["marking"]["finished"], 1) << done.dump() << read_all(dir_ / "run.err");
  EXPECT_EQ(done["marking"]["second"], 0);
  const std::string log = stop_and_log();
  EXPECT_EQ(log.find("ALARM"), std::string::npos) << log;
  EXPECT_NE(log.find("commands: timer 2,"), std::string::npos) << "first was not sent again\n" << log;
}

TEST_F(LiveCellTest, DeviceSignalReachesTheReloadedNetByNameThoughItsIdChanged) {
  // The sensor raises part_present 1.5 s after it starts; before or after the reload, the gate of that name
  // in the net that runs then gets it (the new net numbers its signals differently).
  start(R"(net: before
places: [{id: waiting, tokens: 1}, seen]
transitions: [{id: see, in: [waiting], out: [seen], permissive: [sensor.part_present, start]}]
)",
        "  - {name: sensor, plugin: scripted, params: {set.part_present: 1.5}}\n");
  write_file(dir_, "after.yaml", R"(net: after
places: [{id: waiting, tokens: 1}, seen]
transitions:
  - {id: early, in: [seen], out: [waiting], permissive: [alpha, beta]}
  - {id: see, in: [waiting], out: [seen], permissive: [sensor.part_present]}
)");
  const auto r = run_cellnet("reload " + cell_ + " after.yaml", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto seen = wait_for_status(cell_, dir_, [](const json& s) { return s["marking"]["seen"] == 1; });
  EXPECT_EQ(seen["marking"]["seen"], 1) << seen.dump();
  EXPECT_EQ(seen["net"]["name"], "after");
  EXPECT_EQ(seen["unknown_signals"], 0);
}

/// Device a writes `pose` when WRITE starts (a refused write fails the command); VARIABLES is the net's
/// `variables:` section, empty in the net the cell starts with.
const char* const POSE_NET = R"(net: NAME
places:
  - {id: idle, tokens: 1}
  - {id: writing, action: {device: a, command: WRITE}}
  - written
  - refused
transitions:
  - {id: go, in: [idle], out: [writing], permissive: [start]}
  - {id: ok, in: [writing], out: [written]}
  - {id: bad, in: [writing], out: [refused], permissive: ["failed:writing"]}
VARIABLES)";

std::string pose_net(const std::string& name, const std::string& variables) {
  std::string net = POSE_NET;
  net.replace(net.find("NAME"), 4, name);
  net.replace(net.find("VARIABLES"), 9, variables);
  return net;
}

TEST_F(LiveCellTest, ReloadDefinesTheNewNetsSharedVariablesAndRefusesOneOfAnotherSize) {
  start(pose_net("no_pose", ""),
        "  - {name: a, plugin: scripted, params: {duration: 0.05, write.WRITE: \"pose=1.5,2.5\"}}\n");
  // The new net's variable of the running cell's name but another size cannot be served.
  write_file(dir_, "pose.yaml", pose_net("with_pose", "variables:\n  - {name: pose, doubles: 2, writer: a}\n"));
  write_file(dir_, "pose3.yaml", pose_net("with_pose3", "variables:\n  - {name: pose, doubles: 3, writer: a}\n"));
  write_file(dir_, "stranger.yaml", pose_net("stranger", "variables:\n  - {name: pose, doubles: 2, writer: camera}\n"));
  const auto stranger = run_cellnet("reload " + cell_ + " stranger.yaml --force", dir_);
  EXPECT_EQ(stranger.exit_code, 1) << stranger.out;
  EXPECT_NE(stranger.err.find("shared variable 'pose' names writer device 'camera'"), std::string::npos) << stranger.err;
  // Runs out in `written`, a dead marking: --force.
  const auto reloaded = run_cellnet("reload " + cell_ + " pose.yaml --force", dir_);
  ASSERT_EQ(reloaded.exit_code, 0) << reloaded.err;
  const auto other_size = run_cellnet("reload " + cell_ + " pose3.yaml --force", dir_);
  EXPECT_EQ(other_size.exit_code, 1) << other_size.out;
  EXPECT_NE(other_size.err.find("shared variable 'pose' holds 2 numbers in the running cell and 3 in the new net"),
            std::string::npos)
      << other_size.err;
  // The writer's write is accepted: the variable exists and a holds it.
  ASSERT_EQ(run_cellnet("signal " + cell_ + " start=1", dir_).exit_code, 0);
  const auto done = wait_for_status(cell_, dir_, [](const json& s) {
    return s["marking"]["written"] == 1 || s["marking"]["refused"] == 1;
  });
  EXPECT_EQ(done["marking"]["written"], 1) << done.dump() << read_all(dir_ / "run.err");
  EXPECT_EQ(done["net"]["name"], "with_pose");
}

/// Two independent rings, each one token and one timer: the token count stays 1 per ring whatever net runs.
std::string ring_net(const std::string& name, const std::string& prefix, const std::string& interval,
                     const std::string& extra_gate) {
  std::string net = "net: " + name + "\nplaces:\n";
  for (const char* ring : {"a", "b"}) {
    const std::string r = ring;
    net += "  - {id: " + r + "0, tokens: 1}\n  - id: " + r + "1\n    action: {device: timer_" + r +
           ", command: wait, params: {interval: " + interval + "}}\n  - " + r + "2\n  - id: " + r +
           "3\n    action: {device: timer_" + r + ", command: wait, params: {interval: " + interval + "}}\n";
  }
  net += "transitions:\n";
  for (const char* ring : {"a", "b"}) {
    const std::string r = ring;
    for (int i = 0; i < 4; ++i) {
      net += "  - {id: " + prefix + r + std::to_string(i) + ", in: [" + r + std::to_string(i) + "], out: [" + r +
             std::to_string((i + 1) % 4) + "]" + (i == 0 ? extra_gate : "") + "}\n";
    }
  }
  return net;
}

/// The marking by the control socket itself (the test's own check, not the thing under test).
json marking_of(const std::string& cell) {
  auto answer = ipc::control_request(ipc::control_socket_path(ipc::segment_name(cell)), {{"verb", "status"}},
                                     std::chrono::milliseconds(10000));
  if (!answer.ok() || !answer.value().value("ok", false)) return json::object();
  return answer.value()["result"];
}

int tokens_in(const json& status, const std::string& ring) {
  int sum = 0;
  for (int i = 0; i < 4; ++i) sum += status["marking"].value(ring + std::to_string(i), 0);
  return sum;
}

/// Reloads a cell that fires all the while: every third net is invalid and refused, the others swap in.
class ReloadsUnderLoad : public LiveCellTest {
 protected:
  void run(int count);
};

void ReloadsUnderLoad::run(int count) {
  start(ring_net("ring_one", "t", "0.001", ""),
        "  - {name: timer_a, plugin: timer}\n  - {name: timer_b, plugin: timer}\n");
  write_file(dir_, "one.yaml", ring_net("ring_one", "t", "0.001", ""));
  write_file(dir_, "two.yaml", ring_net("ring_two", "u", "0.002", ", inhibitive: [pause]"));
  write_file(dir_, "bad.yaml", ring_net("ring_bad", "t", "0.001", "") + "  - {id: lost, in: [a0], out: [nowhere]}\n");
  const auto begin = std::chrono::steady_clock::now();
  std::uint64_t firings_before = marking_of(cell_).value("firings", std::uint64_t{0});
  int accepted = 0;
  int refused = 0;
  for (int i = 0; i < count; ++i) {
    const char* file = i % 3 == 0 ? "one.yaml" : i % 3 == 1 ? "two.yaml" : "bad.yaml";
    const auto r = run_cellnet(std::string("reload ") + cell_ + " " + file, dir_);
    if (i % 3 == 2) {
      ASSERT_EQ(r.exit_code, 1) << "reload " << i << " of the invalid net: " << r.out << r.err;
      ASSERT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
      ++refused;
    } else {
      ASSERT_EQ(r.exit_code, 0) << "reload " << i << " of " << file << ": " << r.err;
      ++accepted;
    }
    const auto s = marking_of(cell_);
    ASSERT_EQ(tokens_in(s, "a"), 1) << "after reload " << i << ": " << s.dump();
    ASSERT_EQ(tokens_in(s, "b"), 1) << "after reload " << i << ": " << s.dump();
    ASSERT_EQ(s["net"]["generation"], accepted);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const auto end = marking_of(cell_);
  EXPECT_GT(end["firings"].get<std::uint64_t>(), firings_before + 100) << "the cell kept firing throughout";
  // Running commands survived every swap: a lost one would leave its ring stuck for good.
  const auto later = wait_for_status(cell_, dir_, [&](const json& s) {
    return s["firings"].get<std::uint64_t>() > end["firings"].get<std::uint64_t>() + 20;
  });
  EXPECT_GT(later["firings"].get<std::uint64_t>(), end["firings"].get<std::uint64_t>() + 20) << later.dump();
  EXPECT_EQ(later["alarms"], json::array());
  EXPECT_EQ(refused, count / 3);
  std::printf("%d reloads (%d accepted, %d refused) in %.1f s under load\n", count, accepted, refused, seconds);
}

TEST_F(ReloadsUnderLoad, ManyReloadsUnderLoadLoseNoTokenAndRefuseEveryInvalidNet) { run(CELLNET_RELOAD_COUNT); }

/// The soak version (`tools/test.sh --soak`, ctest label soak).
class SoakReloadsUnderLoad : public ReloadsUnderLoad {};

TEST_F(SoakReloadsUnderLoad, ThousandReloadsUnderLoadLoseNoTokenAndRefuseEveryInvalidNet) { run(1000); }

}  // namespace
}  // namespace cellnet::test
