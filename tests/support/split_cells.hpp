// SPDX-License-Identifier: Apache-2.0
#pragma once
// The split cells the split-run tests share (paper Fig. 10, 11): the carrying cell run whole and split, with the
// checks that the split one does what the whole one does, and the two-controller handover cell.

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "background_cellnet.hpp"
#include "cellnet/sim/world.hpp"
#include "live_cell.hpp"
#include "run_command.hpp"
#include "unique_cell.hpp"

namespace cellnet::test {

#ifdef CELLNET_SANITIZED
inline const std::string SLOW_BUILD_SETS = " --set world.time_scale=4";  // as the other carrying tests
#else
inline const std::string SLOW_BUILD_SETS;
#endif

/// The census the split launcher takes, through each controller's control socket (cell `CELL.CONTROLLER`): the
/// gate messages they sent and received, once every one answers and is idle (nullopt before).
inline std::optional<std::pair<std::uint64_t, std::uint64_t>> split_census(const std::string& cell,
                                                                          const std::vector<std::string>& controllers,
                                                                          const std::filesystem::path& dir) {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  for (const auto& c : controllers) {
    const auto s = run_cellnet("status " + cell + "." + c + " --json", dir);
    if (s.exit_code != 0) return std::nullopt;
    const nlohmann::json split = nlohmann::json::parse(s.out, nullptr, false).value("split", nlohmann::json::object());
    if (!split.value("idle", false)) return std::nullopt;
    sent += split.value("gates_sent", std::uint64_t{0});
    received += split.value("gates_received", std::uint64_t{0});
  }
  return std::pair{sent, received};
}

/// Waits (bounded by `limit`) until the controllers of `cell` are idle with every gate message sent received
/// (sent == received), the same counts twice in a row, as the launcher decides the split cell idle (also after
/// a controller killed and resumed: the counts are of the runs up now). The last census seen.
inline std::optional<std::pair<std::uint64_t, std::uint64_t>> wait_for_balanced_census(
    const std::string& cell, const std::vector<std::string>& controllers, const std::filesystem::path& dir,
    std::chrono::seconds limit) {
  std::optional<std::pair<std::uint64_t, std::uint64_t>> last;
  std::optional<std::pair<std::uint64_t, std::uint64_t>> seen;
  const bool balanced = eventually(
      [&] {
        const auto now = split_census(cell, controllers, dir);
        if (now) seen = now;
        const bool same = now && now->first == now->second && last && *now == *last;
        last = now;
        return same;
      },
      limit);
  if (!balanced && seen) ADD_FAILURE() << "last census of " << cell << ": " << seen->first << " sent, " << seen->second << " received";
  if (!balanced) return std::nullopt;
  return last;
}

/// Per device, the commands `--log-commands` logged, in order, as "COMMAND place".
inline std::map<std::string, std::vector<std::string>> commands_per_device(const std::string& log) {
  std::map<std::string, std::vector<std::string>> out;
  static const std::regex line(R"(command [0-9]+ to ([A-Za-z0-9_-]+): ([A-Za-z0-9_]+) \(place ([^)]+)\))");
  for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it) {
    out[(*it)[1].str()].push_back((*it)[2].str() + " " + (*it)[3].str());
  }
  return out;
}

/// Leaves out the obstacle avoidance passes: they repeat while the robot moves, and how many fit into a move
/// depends on the machine's timing, in a whole cell as much as in a split one.
inline std::map<std::string, std::vector<std::string>> without_avoidance(std::map<std::string, std::vector<std::string>> in) {
  for (auto& [device, list] : in) std::erase_if(list, [](const std::string& c) { return c.starts_with("AVOID "); });
  return in;
}

inline std::size_t delivered(const std::string& cell) {
  std::string error;
  auto world = sim::World::attach({{"cell", cell}}, error);
  EXPECT_TRUE(world.attached()) << error;
  const std::size_t n = world.attached() ? world.snapshot().delivered : 0;
  sim::remove_world(cell);
  return n;
}

/// Runs the carrying cell whole until idle (a fresh world, cell `cell`) and returns its log; it delivers every part.
inline std::string run_whole_carrying_cell(const std::string& cell) {
  const auto whole = run_cellnet("run " + source_path("configs/carrying-sim.yaml") +
                                     " --until-idle --log-commands --set cell=" + cell + SLOW_BUILD_SETS,
                                 scratch_dir());
  EXPECT_EQ(whole.exit_code, 0) << whole.out << whole.err;
  EXPECT_EQ(delivered(cell), 3U);
  return whole.out;
}

/// Every device of the carrying cell got the same commands in the split run (its controllers' logs, `split_log`)
/// as in the whole one, obstacle avoidance aside (and it ran).
inline void expect_same_commands_per_device(const std::string& whole_log, const std::string& split_log) {
  const auto expected = commands_per_device(whole_log);
  const auto got = commands_per_device(split_log);
  for (const char* device : {"vision", "arm", "mobile", "mobile_trajectory", "mobile_tracking"}) {
    ASSERT_TRUE(expected.count(device)) << device << " got no command in the whole cell";
    ASSERT_TRUE(got.count(device)) << device << " got no command in the split cell";
  }
  EXPECT_EQ(without_avoidance(got), without_avoidance(expected));
  EXPECT_GT(got.at("mobile").size(), without_avoidance(got).at("mobile").size()) << "obstacle avoidance ran";
}

/// Runs the carrying cell whole, then split by controller with `split_args` (` --transport dds`), and checks the
/// split one delivers every part, each controller ends well, and each device got the same commands.
inline void expect_split_carrying_cell_does_what_the_whole_does(const std::string& tag, const std::string& split_args) {
  const std::string whole_log = run_whole_carrying_cell(unique_cell(tag + "-whole"));
  const std::string split_cell = unique_cell(tag + "-split");
  const auto split = run_cellnet("run " + source_path("configs/carrying-sim.yaml") +
                                     " --until-idle --log-commands --split-by controller --set cell=" + split_cell +
                                     split_args + SLOW_BUILD_SETS,
                                 scratch_dir());
  ASSERT_EQ(split.exit_code, 0) << split.out << split.err;
  EXPECT_EQ(delivered(split_cell), 3U);
  EXPECT_NE(split.out.find("split cell '" + split_cell + "' into 4 controllers"), std::string::npos) << split.out;
  EXPECT_NE(split.out.find("trajectory: cell " + split_cell + ".trajectory, devices: mobile_trajectory"),
            std::string::npos)
      << split.out;
  EXPECT_NE(split.out.find("every controller is idle and no gate message is in flight"), std::string::npos) << split.out;
  EXPECT_NE(split.out.find("exit codes: arm 0 mobile 0 trajectory 0 tracking 0"), std::string::npos) << split.out;
  // One supervisor per controller, each with its own summary.
  for (const char* c : {"arm", "mobile", "trajectory", "tracking"}) {
    EXPECT_NE(split.out.find("summary: cell " + split_cell + "." + c + ","), std::string::npos) << c << "\n" << split.out;
  }
  expect_same_commands_per_device(whole_log, split.out);
}

/// How often `text` holds `what`.
inline std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

/// `text` with every `from` replaced by `to`.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

/// The generation of the net each controller of split cell `cell` runs, "CONTROLLER GEN" joined by spaces.
inline std::string part_generations(const std::string& cell, const std::filesystem::path& dir) {
  std::string out;
  for (const char* c : {"arm", "mobile", "trajectory", "tracking"}) {
    const auto r = run_cellnet("status " + cell + "." + c + " --json", dir);
    const auto status = nlohmann::json::parse(r.out, nullptr, false);
    out += (out.empty() ? "" : " ") + std::string(c) + " " +
           (status.is_object() ? std::to_string(status["net"].value("generation", -1)) : std::string("?"));
  }
  return out;
}

/// Runs the carrying cell whole, then split by controller with `split_args` (` --transport dds`) and reloaded
/// while it runs: after the first part is delivered, with a net that only relabels a place (every controller
/// swaps; the task goes on and every device gets the same commands as in the whole cell); at rest, with a net
/// that renames `avoidance_idle`, which holds the mobile controller's token (mobile refuses, so none swaps).
inline void expect_split_carrying_cell_reloads_while_it_runs(const std::string& tag, const std::string& split_args) {
  const std::string whole_log = run_whole_carrying_cell(unique_cell(tag + "-whole"));
  const auto dir = scratch_dir();
  // The nets beside their subnets and programs, which they name relative to themselves.
  std::filesystem::copy(source_path("nets"), dir / "nets", std::filesystem::copy_options::recursive);
  const std::string net = read_all(dir / "nets/carrying.yaml");
  write_file(dir / "nets", "relabelled.yaml",
             replaced(net, "label: \"Mobile robot at home\"", "label: \"Mobile robot parked at home\""));
  write_file(dir / "nets", "renamed.yaml", replaced(net, "avoidance_idle", "avoidance_waiting"));
  const std::string cell = unique_cell(tag + "-reload");
  std::vector<std::string> args{"run", source_path("configs/carrying-sim.yaml"), "--log-commands", "--split-by",
                                "controller", "--set", "cell=" + cell};
  std::istringstream extra(split_args + SLOW_BUILD_SETS);
  for (std::string word; extra >> word;) args.push_back(word);
  BackgroundCellnet run(args, dir, "split");
  // (Counted by the UNLOAD commands in the log: the device's own lines on stderr may come late.)
  const std::string unload = "to mobile: UNLOAD (";
  ASSERT_TRUE(eventually([&] { return occurrences(run.out(), unload) >= 1; },
                         std::chrono::seconds(120)))
      << run.out() << run.err();
  const auto accepted = run_cellnet("reload " + cell + " nets/relabelled.yaml", dir);
  EXPECT_EQ(accepted.exit_code, 0) << accepted.out << accepted.err << run.out();
  EXPECT_NE(accepted.out.find("generation 1"), std::string::npos) << accepted.out;
  EXPECT_EQ(part_generations(cell, dir), "arm 1 mobile 1 trajectory 1 tracking 1");
  const std::string log = run.out();
  const auto swapped = log.find("RELOAD generation 1 of the split cell");
  ASSERT_NE(swapped, std::string::npos) << log;
  EXPECT_LT(occurrences(log.substr(0, swapped), unload), 3U) << "reloaded before the task's end\n" << log;
  // The task goes on to its end on the new nets: back at rest, avoidance idle, arm home.
  ASSERT_TRUE(eventually([&] { return occurrences(run.out(), unload) == 3; },
                         std::chrono::seconds(180)))
      << run.out() << run.err();
  const auto rest = wait_for_status(cell + ".mobile", dir, [](const nlohmann::json& s) {
    return s["marking"].value("avoidance_idle", 0) == 1 && s["marking"].value("mobile_return_home", 0) == 0 &&
           s["marking"].value("arm_idle", 0) == 1;
  });
  ASSERT_EQ(rest["marking"].value("avoidance_idle", 0), 1) << rest.dump();
  const auto refused = run_cellnet("reload " + cell + " nets/renamed.yaml", dir);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("no controller swapped"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("controller mobile refused:"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("place 'avoidance_idle' holds 1 token(s)"), std::string::npos) << refused.err;
  for (const char* other : {"arm", "trajectory", "tracking"}) {
    EXPECT_EQ(refused.err.find("controller " + std::string(other) + " refused"), std::string::npos) << refused.err;
  }
  EXPECT_EQ(part_generations(cell, dir), "arm 1 mobile 1 trajectory 1 tracking 1") << "none swapped";
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(std::chrono::seconds(90)), 0) << run.out() << run.err();
  EXPECT_EQ(delivered(cell), 3U);
  expect_same_commands_per_device(whole_log, run.out());
}

/// Writes `cell.yaml` of cell `cell` over `net.yaml`: the scripted devices `a` and `b` with the parameters
/// `a_params` and `b_params` (YAML flow-mapping entries), started at once.
inline void write_two_scripted_devices_cell(const std::filesystem::path& dir, const std::string& cell,
                                            const std::string& a_params, const std::string& b_params) {
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: a, plugin: scripted, params: {" + a_params +
                 "}}\n  - {name: b, plugin: scripted, params: {" + b_params + "}}\nautostart: true\n");
}

// Two controllers and a shared transition: `left`'s device writes a shared variable and raises a signal that
// `right` reads; `right`'s device checks the value. Each part is a cell of its own for `cellnet status`.
inline std::string write_handover_cell(const std::filesystem::path& dir, const std::string& cell, const std::string& extra) {
  write_file(dir, "net.yaml", R"(net: handover
places:
  - {id: a_idle, tokens: 1, controller: left}
  - {id: a_work, controller: left, action: {device: a, command: WORK}}
  - {id: a_ready, controller: left}
  - {id: a_done, controller: left}
  - {id: b_idle, tokens: 1, controller: right}
  - {id: b_work, controller: right, action: {device: b, command: CHECK}}
  - {id: b_done, controller: right}
transitions:
  - {id: go, in: [a_idle], out: [a_work], permissive: [start], controller: left}
  - {id: worked, in: [a_work], out: [a_ready], controller: left}
  - {id: hand_over, in: [a_ready, b_idle], out: [a_done, b_work], permissive: [a.part_present]}
  - {id: checked, in: [b_work], out: [b_done], permissive: [a.part_present], controller: right}
variables:
  - {name: pose, doubles: 2, writer: a}
)");
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n"
                 "  - {name: a, plugin: scripted, params: {duration: 0.2, write.WORK: \"pose=1.5,2.5\", "
                 "set.part_present: 0.05}}\n"
                 "  - {name: b, plugin: scripted, params: {duration: 0.2, expect.CHECK: \"pose=1.5,2.5\"" + extra + "}}\n"
                 "autostart: true\n");
  return cell;
}

/// The handover cell (write_handover_cell, b's CHECK long) split with `split_args` and reloaded while b checks:
/// a net that only labels a place swaps both controllers; one that renames the marked b_work is refused by
/// right (none swaps); one with other controllers, and an invalid one, are refused before any controller is
/// asked; a controller asked on its own points at the split cell.
inline void expect_split_handover_cell_reloads_while_it_runs(const std::string& tag, const std::string& split_args) {
  const auto dir = scratch_dir();
  // (b's CHECK outlasts the test, also under the sanitizers: it is still running at the end.)
  const std::string cell = write_handover_cell(dir, unique_cell(tag), ", duration.CHECK: 600");
  const std::string net = read_all(dir / "net.yaml");
  write_file(dir, "labelled.yaml", replaced(net, "{id: a_done, controller: left}", "{id: a_done, label: Done, controller: left}"));
  write_file(dir, "renamed.yaml", replaced(net, "b_work", "b_checking"));
  write_file(dir, "others.yaml", replaced(net, "controller: right", "controller: checker"));
  write_file(dir, "invalid.yaml", replaced(net, "out: [b_done]", "out: [b_gone]"));
  std::vector<std::string> args{"run", "cell.yaml", "--split-by", "controller"};
  std::istringstream extra(split_args);
  for (std::string word; extra >> word;) args.push_back(word);
  BackgroundCellnet run(args, dir, "run");
  auto generation = [&](const std::string& part) {
    const auto s = wait_for_status(cell + "." + part, dir, [](const nlohmann::json&) { return true; });
    return s.is_object() ? s["net"].value("generation", -1) : -1;
  };
  ASSERT_TRUE(eventually([&] {
    const auto s = run_cellnet("status " + cell + ".right --json", dir);
    return s.exit_code == 0 && nlohmann::json::parse(s.out)["marking"].value("b_work", 0) == 1;
  })) << run.out() << run.err();
  // (--force: this net ends, in a dead marking, which the analysis of a reload refuses otherwise.)
  const auto accepted = run_cellnet("reload " + cell + " labelled.yaml --force --json", dir);
  ASSERT_EQ(accepted.exit_code, 0) << accepted.out << accepted.err << run.out();
  const auto answer = nlohmann::json::parse(accepted.out);
  EXPECT_EQ(answer["generation"], 1) << answer.dump();
  EXPECT_FALSE(answer["warnings"].empty()) << "the dead end --force let through: " << answer.dump();
  ASSERT_EQ(answer["controllers"].size(), 2U) << answer.dump();
  EXPECT_EQ(answer["controllers"][1]["swap"]["generation"], 1) << answer.dump();
  EXPECT_EQ(generation("left"), 1);
  EXPECT_EQ(generation("right"), 1);
  EXPECT_NE(run.out().find("[left] RELOAD generation 1"), std::string::npos) << run.out();
  EXPECT_NE(run.out().find("[right] RELOAD generation 1"), std::string::npos) << run.out();
  const auto renamed = run_cellnet("reload " + cell + " renamed.yaml --force", dir);
  EXPECT_EQ(renamed.exit_code, 1) << renamed.out << renamed.err;
  EXPECT_NE(renamed.err.find("controller right refused:"), std::string::npos) << renamed.err;
  EXPECT_NE(renamed.err.find("place 'b_work' holds 1 token(s)"), std::string::npos) << renamed.err;
  EXPECT_NE(renamed.err.find("no controller swapped"), std::string::npos) << renamed.err;
  const auto others = run_cellnet("reload " + cell + " others.yaml", dir);
  EXPECT_EQ(others.exit_code, 1) << others.out << others.err;
  EXPECT_NE(others.err.find("the new net's controllers are left, checker, the running cell's left, right"),
            std::string::npos)
      << others.err;
  const auto invalid = run_cellnet("reload " + cell + " invalid.yaml", dir);
  EXPECT_EQ(invalid.exit_code, 1) << invalid.out << invalid.err;
  EXPECT_NE(invalid.err.find("invalid.yaml:"), std::string::npos) << invalid.err;
  const auto part = run_cellnet("reload " + cell + ".left labelled.yaml --force", dir);
  EXPECT_EQ(part.exit_code, 1) << part.out << part.err;
  EXPECT_NE(part.err.find("reload the split cell (`cellnet reload " + cell + " NET`)"), std::string::npos) << part.err;
  EXPECT_EQ(generation("left"), 1) << "nothing refused swapped";
  EXPECT_EQ(generation("right"), 1);
  // The cell goes on on the new net: b's CHECK still runs, the handshake done before the swap stays done.
  const auto right = wait_for_status(cell + ".right", dir, [](const nlohmann::json&) { return true; });
  EXPECT_EQ(right["marking"].value("b_work", 0), 1) << right.dump();
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.out() << run.err();
  sim::remove_world(cell);
}

/// How one part of a split cell is started: `cellnet` arguments, and the program when not cellnet itself
/// (`ip netns exec HOST cellnet ...` on a host of a multi-host test).
struct PartCommand {
  std::vector<std::string> args;
  std::string program;
};

/// The handover cell (write_handover_cell) with a journal (each part journals its own net part), a's WORK long
/// (5 s) so a fault can come while it runs, and a branch for WORK's failure that does it again as a new command:
/// a device stopped mid-command (controller_lost stops every device) or gone with its controller fails it.
inline std::string write_retrying_handover_cell(const std::filesystem::path& dir, const std::string& cell_name) {
  const std::string cell = write_handover_cell(dir, cell_name, "");
  std::string config = read_all(dir / "cell.yaml");
  config.replace(config.find("duration: 0.2, write.WORK"), std::strlen("duration: 0.2"), "duration: 5");
  write_file(dir, "cell.yaml", config + "journal: cell.journal\n");
  std::string net = read_all(dir / "net.yaml");
  net.insert(net.find("transitions:\n"), "  - {id: a_retry, controller: left}\n");
  net.insert(net.find("variables:\n"),
             "  - {id: work_failed, in: [a_work], out: [a_retry], permissive: [\"failed:a_work\"], controller: left}\n"
             "  - {id: work_again, in: [a_retry], out: [a_work], controller: left}\n");
  write_file(dir, "net.yaml", net);
  return cell;
}

/// The retrying handover cell (write_retrying_handover_cell), its two parts started one by one as `start_part`
/// says; `left` is killed with -9 at a random moment of its device's WORK and restarted with `--resume`:
/// `right` raises controller_lost.left, the resumed part rejoins from its own journal (WORK, whose device died
/// with it, fails and the net does it again), the operator acks, and the shared transition and b's check
/// complete, each command made once across the kill.
inline void expect_killed_part_resumes_and_cell_completes(
    const std::filesystem::path& dir, const std::string& cell_name,
    const std::function<PartCommand(const std::string& part)>& start_part) {
  const std::string cell = write_retrying_handover_cell(dir, cell_name);
  sim::remove_world(cell);
  auto start = [&](const std::string& part, const std::string& log, bool resume) {
    PartCommand command = start_part(part);
    if (resume) command.args.emplace_back("--resume");
    return std::make_unique<BackgroundCellnet>(command.args, dir, log, false, command.program);
  };
  auto left = start("left", "left", false);
  auto right = start("right", "right", false);
  ASSERT_TRUE(eventually([&] { return left->out().find("command 1 to a: WORK") != std::string::npos; },
                         std::chrono::seconds(90)))
      << left->out() << left->err() << right->out() << right->err();
  std::mt19937 random(std::random_device{}());
  const int delay_ms = std::uniform_int_distribution<int>(0, 2000)(random);
  SCOPED_TRACE("killed " + std::to_string(delay_ms) + " ms into WORK");
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  left->signal(SIGKILL);
  left->wait();
  const std::string first_left = left->out();
  ASSERT_TRUE(eventually([&] { return right->out().find("ALARM controller_lost.left") != std::string::npos; },
                         std::chrono::seconds(60)))
      << right->out() << right->err();
  EXPECT_TRUE(std::filesystem::exists(dir / "cell.left.journal"));
  EXPECT_TRUE(std::filesystem::exists(dir / "cell.right.journal"));
  auto resumed = start("left", "left-resumed", true);
  ASSERT_TRUE(eventually([&] { return resumed->out().find("cell.left.journal (") != std::string::npos; },
                         std::chrono::seconds(90)))
      << resumed->out() << resumed->err();
  const auto ack = run_cellnet("ack " + cell + ".right controller_lost.left", dir);
  EXPECT_EQ(ack.exit_code, 0) << ack.out << ack.err;
  const auto done =
      wait_for_status(cell + ".right", dir, [](const nlohmann::json& s) { return s["marking"]["b_done"] == 1; });
  EXPECT_EQ(done["marking"]["b_done"], 1) << done.dump() << "\n" << right->out() << resumed->out() << resumed->err();
  // The gate census balances across the kill: the resumed run and the others count what passed between the
  // runs up now, so the launcher's idle detection sees nothing in flight.
  EXPECT_TRUE(wait_for_balanced_census(cell, {"left", "right"}, dir, std::chrono::seconds(60)))
      << right->out() << resumed->out();
  resumed->signal(SIGTERM);
  right->signal(SIGTERM);
  EXPECT_EQ(resumed->wait(), 0) << resumed->out() << resumed->err();
  EXPECT_EQ(right->wait(), 0) << right->out() << right->err();
  const std::string left_logs = first_left + resumed->out();
  // Each command made once across the kill: WORK's command 1 is not sent again (it fails: the device that had
  // it is gone), the net's branch makes command 2; b's check found what a wrote.
  EXPECT_EQ(occurrences(left_logs, "command 1 to a: WORK"), 1U) << left_logs;
  EXPECT_NE(resumed->out().find("cannot say what became of command 1: it fails"), std::string::npos)
      << resumed->out();
  EXPECT_EQ(occurrences(left_logs, "command 2 to a: WORK"), 1U) << left_logs;
  EXPECT_EQ(left_logs.find("command 3 to a"), std::string::npos) << left_logs;
  EXPECT_EQ(occurrences(right->out(), "command 1 to b: CHECK"), 1U) << right->out();
  EXPECT_EQ(right->out().find("command 2 to b"), std::string::npos) << right->out();
  EXPECT_EQ(right->out().find("failed:b_work"), std::string::npos) << right->out();
  EXPECT_NE(right->out().find("final marking: b_done"), std::string::npos) << right->out();
  sim::remove_world(cell);
}

/// Fig. 18 with two holders each way: `m` (left's) guards `pose`; a's WORK writes it, b's CHECK expects it and
/// b's WRITE writes another value, which a's VERIFY expects when a takes m again.
inline std::string write_mutex_round_trip_cell(const std::filesystem::path& dir, const std::string& cell) {
  write_file(dir, "net.yaml", R"(net: mutex_round_trip
places:
  - {id: a_idle, tokens: 1, controller: left}
  - {id: m, tokens: 1, mutex: true, controller: left}
  - {id: a_work, controller: left, action: {device: a, command: WORK}}
  - {id: a_done, controller: left}
  - {id: a_wait, controller: left}
  - {id: a_verify, controller: left, action: {device: a, command: VERIFY}}
  - {id: a_end, controller: left}
  - {id: b_idle, tokens: 1, controller: right}
  - {id: b_wait, controller: right}
  - {id: b_check, controller: right, action: {device: b, command: CHECK}}
  - {id: b_write, controller: right, action: {device: b, command: WRITE}}
  - {id: b_done, controller: right}
transitions:
  - {id: a_take, in: [a_idle, m], out: [a_work], permissive: [start], controller: left}
  - {id: a_give, in: [a_work], out: [a_done, m], controller: left}
  - {id: b_go, in: [b_idle], out: [b_wait], permissive: [place:a_done], controller: right}
  - {id: b_take, in: [b_wait, m], out: [b_check], controller: right}
  - {id: b_checked, in: [b_check], out: [b_write], controller: right}
  - {id: b_give, in: [b_write], out: [b_done, m], controller: right}
  - {id: a_again, in: [a_done], out: [a_wait], permissive: [place:b_done], controller: left}
  - {id: a_retake, in: [a_wait, m], out: [a_verify], controller: left}
  - {id: a_finish, in: [a_verify], out: [a_end, m], controller: left}
variables:
  - {name: pose, doubles: 2, mutex: m}
)");
  write_two_scripted_devices_cell(dir, cell,
                                  "duration: 0.2, duration.WORK: 30, write.WORK: \"pose=1.5,2.5\", "
                                  "expect.VERIFY: \"pose=3.5,4.5\"",
                                  "duration: 0.2, expect.CHECK: \"pose=1.5,2.5\", write.WRITE: \"pose=3.5,4.5\"");
  return cell;
}

/// The handover cell (write_handover_cell) journaled, a's WORK long, its two parts started one by one as
/// `start_part` says (no launcher), reloaded through `left`'s control socket while WORK runs (`cellnet reload
/// CELL NET`, which finds a part here, then `CELL.left`): a net renaming right's b_done and checked swaps both parts (right gets the
/// net's text over DDS and stores it beside its journal, which names that copy); one renaming right's marked
/// b_idle is refused by right and neither swaps; the task goes on and ends in the renamed place. Then right is
/// killed with -9: once left raised controller_lost.right, a reload is refused naming it; and right resumed
/// from its journal runs the reloaded net (the stored copy).
inline void expect_parts_started_one_by_one_reload_together(
    const std::filesystem::path& dir, const std::string& cell_name,
    const std::function<PartCommand(const std::string& part)>& start_part) {
  const std::string cell = write_handover_cell(dir, cell_name, "");
  std::string config = read_all(dir / "cell.yaml");
  // WORK outlasts both reloads, also under the sanitizers.
  config.replace(config.find("duration: 0.2, write.WORK"), std::strlen("duration: 0.2"), "duration: 25");
  write_file(dir, "cell.yaml", config + "journal: cell.journal\n");
  const std::string net = read_all(dir / "net.yaml");
  const std::string renamed = replaced(replaced(net, "b_done", "b_finished"), "id: checked", "id: b_checked");
  write_file(dir, "renamed.yaml", renamed);
  write_file(dir, "marked.yaml", replaced(renamed, "b_idle", "b_waiting"));
  sim::remove_world(cell);
  std::vector<std::unique_ptr<BackgroundCellnet>> run;
  for (const std::string part : {"left", "right"}) {
    PartCommand command = start_part(part);
    run.push_back(std::make_unique<BackgroundCellnet>(command.args, dir, part, false, command.program));
  }
  const auto logs = [&] { return run[0]->out() + run[0]->err() + run[1]->out() + run[1]->err(); };
  auto generation = [&](const std::string& part) {
    const auto s = wait_for_status(cell + "." + part, dir, [](const nlohmann::json&) { return true; });
    return s.is_object() ? s["net"].value("generation", -1) : -1;
  };
  ASSERT_TRUE(eventually([&] { return run[0]->out().find("command 1 to a: WORK") != std::string::npos; },
                         std::chrono::seconds(90)))
      << logs();
  // The split cell's name reaches a part running here (left's name sorts first). (--force: this net ends in a
  // dead marking, which the analysis of a reload refuses otherwise.)
  const auto accepted = run_cellnet("reload " + cell + " renamed.yaml --force --json", dir);
  ASSERT_EQ(accepted.exit_code, 0) << accepted.out << accepted.err << logs();
  const auto answer = nlohmann::json::parse(accepted.out);
  EXPECT_EQ(answer["generation"], 1) << answer.dump();
  ASSERT_EQ(answer["controllers"].size(), 2U) << answer.dump();
  EXPECT_EQ(answer["controllers"][1]["controller"], "right") << answer.dump();
  EXPECT_EQ(answer["controllers"][1]["swap"]["generation"], 1) << answer.dump();
  EXPECT_EQ(generation("left"), 1);
  EXPECT_EQ(generation("right"), 1);
  // Right loaded the text it was sent, stored beside its journal, and its journal names that copy.
  std::string stored;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("cell.right.journal.") && name.ends_with(".renamed.yaml")) stored = e.path().string();
  }
  ASSERT_FALSE(stored.empty()) << "no copy of the net beside right's journal";
  EXPECT_EQ(read_all(stored), renamed);
  EXPECT_NE(read_all(dir / "cell.right.journal").find(stored), std::string::npos);
  // A net renaming the place right's token is on: right refuses it, and neither swaps.
  const auto refused = run_cellnet("reload " + cell + ".left marked.yaml --force", dir);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("controller right refused:"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("place 'b_idle' holds 1 token(s)"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("no controller swapped"), std::string::npos) << refused.err;
  EXPECT_EQ(generation("left"), 1) << "nothing refused swapped";
  EXPECT_EQ(generation("right"), 1);
  // The task goes on over the new net: the hand-over, b's check, the renamed transition and place.
  const auto done = wait_for_status(cell + ".right", dir,
                                    [](const nlohmann::json& s) { return s["marking"].value("b_finished", 0) == 1; });
  EXPECT_EQ(done["marking"].value("b_finished", 0), 1) << done.dump() << "\n" << logs();
  EXPECT_EQ(occurrences(run[0]->out(), "to a: WORK"), 1U) << run[0]->out();
  EXPECT_EQ(occurrences(run[1]->out(), "to b: CHECK"), 1U) << run[1]->out();
  // A lost controller is a refusal.
  run[1]->signal(SIGKILL);
  run[1]->wait();
  ASSERT_TRUE(eventually([&] { return run[0]->out().find("ALARM controller_lost.right") != std::string::npos; },
                         std::chrono::seconds(60)))
      << logs();
  const auto lost = run_cellnet("reload " + cell + ".left renamed.yaml --force", dir);
  EXPECT_EQ(lost.exit_code, 1) << lost.out << lost.err;
  EXPECT_NE(lost.err.find("controller right is lost"), std::string::npos) << lost.err;
  EXPECT_EQ(generation("left"), 1);
  // Right started again with --resume runs the net its journal names: the copy of the text it was sent.
  PartCommand again = start_part("right");
  again.args.emplace_back("--resume");
  BackgroundCellnet resumed(again.args, dir, "right-resumed", false, again.program);
  EXPECT_TRUE(eventually([&] { return resumed.out().find("resuming net " + stored) != std::string::npos; },
                         std::chrono::seconds(90)))
      << resumed.out() << resumed.err();
  const auto back = wait_for_status(cell + ".right", dir,
                                    [](const nlohmann::json& s) { return s["marking"].value("b_finished", 0) == 1; });
  EXPECT_EQ(back["marking"].value("b_finished", 0), 1) << back.dump() << "\n" << resumed.out() << resumed.err();
  resumed.signal(SIGTERM);
  EXPECT_EQ(resumed.wait(), 0) << resumed.out() << resumed.err();
  run[0]->signal(SIGTERM);
  EXPECT_EQ(run[0]->wait(), 0) << logs();
  sim::remove_world(cell);
}

}  // namespace cellnet::test
