// SPDX-License-Identifier: Apache-2.0
// `cellnet stats RECORD`, the live `status --json` key `stats` and the exit summary's cycle line, checked against a
// scripted cell whose durations are known, across a kill and a resume, and on bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "background_cellnet.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"
#include "unique_cell.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;

/// After `begin` (gate `start`), three parts, each worked by `arm` (WORK, 0.3 s) and rested by `arm2` (REST, 0.2 s); `back` is the cycle.
/// With `hold`, a long command of `holder` keeps the cell from idling (so it can be killed after the last part),
/// and the net ends it either way.
std::string parts_net(bool hold) {
  std::string net = "net: parts\ncycle: back\nplaces:\n"
                    "  - {id: ready, tokens: 1}\n  - idle\n  - {id: parts, tokens: 3, capacity: 3}\n"
                    "  - {id: work, action: {device: arm, command: WORK}}\n"
                    "  - {id: rest, action: {device: arm2, command: REST}}\n";
  if (hold) net += "  - {id: hold, action: {device: holder, command: HOLD}}\n  - held\n";
  net += std::string("transitions:\n  - {id: begin, in: [ready], out: [idle") + (hold ? ", hold" : "") +
         "], permissive: [start]}\n"
         "  - {id: go, in: [idle, parts], out: [work]}\n"
         "  - {id: half, in: [work], out: [rest]}\n  - {id: back, in: [rest], out: [idle]}\n";
  if (hold) {
    net += "  - {id: hold_done, in: [hold], out: [held]}\n"
           "  - {id: hold_lost, in: [hold], out: [held], permissive: [\"failed:hold\"]}\n";
  }
  return net;
}

std::string parts_cell(const std::string& cell, bool hold) {
  return "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
         "/lib]\ndevices:\n"
         "  - {name: arm, plugin: scripted, params: {duration: 0.3, summary.WORK: parts_worked}}\n"
         "  - {name: arm2, plugin: scripted, params: {duration: 0.2}}\n" +
         (hold ? "  - {name: holder, plugin: scripted, params: {duration: 600}}\njournal: cell.journal\n" : "") +
         "limits: {step_period_s: 0.001, heartbeat_s: 2.0}\n";
}

const json& named(const json& list, const char* key, const std::string& name) {
  for (const auto& e : list) {
    if (e[key] == name) return e;
  }
  static const json none = json::object();
  ADD_FAILURE() << "no " << key << " '" << name << "' in " << list.dump();
  return none;
}

std::uint64_t firings_of(const std::string& cell, const std::filesystem::path& dir) {
  const auto r = run_cellnet("status " + cell + " --json", dir);
  return r.exit_code == 0 ? json::parse(r.out)["firings"].get<std::uint64_t>() : 0;
}

/// The durations of `place`'s commands in a record, from its own command and status events.
std::vector<double> durations_in_record(const std::string& record, const std::string& place) {
  std::istringstream lines(record);
  std::string line;
  std::map<std::uint64_t, double> started;
  std::vector<double> out;
  while (std::getline(lines, line)) {
    const json e = json::parse(line);
    if (e.value("place", "") != place) continue;
    if (e["type"] == "command") started[e["seq"].get<std::uint64_t>()] = e["t"].get<double>();
    if (e["type"] == "status") out.push_back(e["t"].get<double>() - started.at(e["seq"].get<std::uint64_t>()));
  }
  return out;
}

TEST(CliStats, ARecordOfAScriptedCellGivesItsDurationsUtilisationFiringsAndCycleTime) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell("stats");
  write_file(dir, "net.yaml", parts_net(false));
  write_file(dir, "cell.yaml", parts_cell(cell, false));
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; }, std::chrono::seconds(60)))
      << run.err();
  BackgroundCellnet recorder({"trace", cell, "--record", "run.rec"}, dir, "recorder");
  ASSERT_TRUE(eventually([&] { return read_all(dir / "run.rec").find("\"type\":\"device\"") != std::string::npos; }))
      << recorder.err();
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  ASSERT_TRUE(eventually([&] { return firings_of(cell, dir) >= 10; }, std::chrono::seconds(120))) << run.err();

  // The live cell's figures: the same unit, through the control socket.
  const auto status = run_cellnet("status " + cell + " --json", dir);
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const json live = json::parse(status.out)["stats"];
  EXPECT_EQ(named(live["places"], "place", "work")["count"], 3);
  EXPECT_EQ(live["cycle"]["transition"], "back");
  EXPECT_EQ(live["cycle"]["firings"], 3);

  run.signal(SIGTERM);
  ASSERT_EQ(run.wait(), 0) << run.err();
  ASSERT_EQ(recorder.wait(), 0) << recorder.err();
  // The exit summary prints the cycle time from the same figures.
  EXPECT_NE(run.out().find("summary: cycle back: 3 firings, "), std::string::npos) << run.out();

  const auto r = run_cellnet("stats run.rec --json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  const std::string record = read_all(dir / "run.rec");
  const std::string events = record.substr(record.find('\n') + 1);
  for (const auto& [place, device, scripted] :
       std::vector<std::tuple<std::string, std::string, double>>{{"work", "arm", 0.3}, {"rest", "arm2", 0.2}}) {
    SCOPED_TRACE(place);
    const json& p = named(j["places"], "place", place);
    EXPECT_EQ(p["device"], device);
    EXPECT_EQ(p["count"], 3);
    // A scripted command takes at least its duration on the cell clock; how much longer depends on the machine.
    EXPECT_GE(p["min_s"].get<double>(), scripted - 1e-6);
    const auto seen = durations_in_record(events, place);
    ASSERT_EQ(seen.size(), 3U);
    double mean = 0, most = 0;
    for (const double d : seen) {
      mean += d / 3;
      most = std::max(most, d);
    }
    EXPECT_NEAR(p["mean_s"].get<double>(), mean, 1e-9);
    EXPECT_NEAR(p["max_s"].get<double>(), most, 1e-9);
    EXPECT_NEAR(p["p95_s"].get<double>(), most, 1e-9);  // nearest rank of 3: the largest
    const json& d = named(j["devices"], "device", device);
    EXPECT_EQ(d["commands"], 3);
    EXPECT_NEAR(d["busy_s"].get<double>(), 3 * mean, 1e-9);  // one command at a time: busy = the durations' sum
    EXPECT_NEAR(d["busy_s"].get<double>() + d["idle_s"].get<double>(), j["to_s"].get<double>() - j["from_s"].get<double>(),
                1e-9);
    EXPECT_LE(d["utilisation"].get<double>(), 1.0);
  }
  EXPECT_EQ(named(j["transitions"], "transition", "go")["firings"], 3);
  EXPECT_EQ(named(j["transitions"], "transition", "begin")["firings"], 1);
  EXPECT_EQ(named(j["transitions"], "transition", "half")["firings"], 3);
  const json& cycle = j["cycle"];
  EXPECT_EQ(cycle["transition"], "back");
  EXPECT_EQ(cycle["firings"], 3);
  EXPECT_EQ(cycle["count"], 2);
  EXPECT_GE(cycle["min_s"].get<double>(), 0.5 - 1e-6);  // a part takes WORK and REST one after the other

  // Another cycle transition on the command line; and the text form.
  const auto by_go = run_cellnet("stats run.rec --cycle go --json", dir);
  ASSERT_EQ(by_go.exit_code, 0) << by_go.err;
  EXPECT_EQ(json::parse(by_go.out)["cycle"]["transition"], "go");
  const auto text = run_cellnet("stats run.rec", dir);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("cycle time between successive firings of back: 3 firings, 2 cycles"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("utilisation"), std::string::npos) << text.out;
}

TEST(CliStats, BadInputIsRefusedWithFileLineAndColumn) {
  const auto dir = scratch_dir();
  write_file(dir, "bad.rec", "not json\n");
  auto r = run_cellnet("stats bad.rec", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.rec:1:1: "), std::string::npos) << r.err;
  r = run_cellnet("stats missing.rec", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.rec:1:1: error: cannot read the record"), std::string::npos) << r.err;
  const std::string header =
      R"({"type":"header","format":"cellnet-record","version":1,"cell":"c","net":{"net":{"cycle":""},)"
      R"("transitions":[{"id":"go"},{"id":"back"}]}})";
  write_file(dir, "cut.rec", header + "\n" + R"({"type":"fire","transition":"go","t":1.0})" + "\n" +
                                 R"({"type":"fire","t":2.0})" + "\n");
  r = run_cellnet("stats cut.rec", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cut.rec:3:1: error: a `fire` event without its `transition`"), std::string::npos) << r.err;
  write_file(dir, "ok.rec", header + "\n" + R"({"type":"fire","transition":"go","t":1.0})" + "\n");
  r = run_cellnet("stats ok.rec --cycle bak", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("ok.rec:1:1: error: --cycle 'bak' is not a transition of the recorded net (did you mean 'back'?)"),
            std::string::npos)
      << r.err;
  r = run_cellnet("stats ok.rec", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no cycle transition"), std::string::npos) << r.out;
  EXPECT_EQ(run_cellnet("stats", dir).exit_code, 2);
}

TEST(CliStats, TheExitSummaryKeepsWhatCameBeforeACrashAfterAResume) {
  const auto dir = scratch_dir();
  const std::string cell = unique_cell("stats-resume");
  write_file(dir, "net.yaml", parts_net(true));
  write_file(dir, "cell.yaml", parts_cell(cell, true) + "autostart: true\n");
  {
    BackgroundCellnet first({"run", "cell.yaml", "--until-idle"}, dir, "first");
    // Killed after the last part: the journal holds the third `back` and the devices' summary.
    ASSERT_TRUE(eventually(
        [&] {
          const std::string journal = read_all(dir / "cell.journal");
          std::size_t backs = 0;
          for (auto at = journal.find("\"transition\":\"back\""); at != std::string::npos;
               at = journal.find("\"transition\":\"back\"", at + 1)) {
            ++backs;
          }
          return backs == 3 && journal.find("\"parts_worked\"") != std::string::npos;
        },
        std::chrono::seconds(120)))
        << first.err();
    first.signal(SIGKILL);
    EXPECT_EQ(first.wait(), 128 + SIGKILL);
  }
  // The resumed cell's holder cannot know its command (an in-process device died with the supervisor): it
  // fails, the net ends it, and the cell goes idle.
  BackgroundCellnet resumed({"run", "cell.yaml", "--until-idle", "--resume"}, dir, "resumed");
  ASSERT_EQ(resumed.wait(std::chrono::seconds(120)), 0) << resumed.out() << resumed.err();
  const std::string out = resumed.out();
  EXPECT_NE(out.find("summary: cycle back: 3 firings, "), std::string::npos) << out;
  EXPECT_NE(out.find("(mean of 2;"), std::string::npos) << out;
  EXPECT_NE(out.find("summary: 3 parts worked ("), std::string::npos) << out;
}

TEST(CliPaperCells, EachFigureCellRunsToItsEndAgainstItsDevices) {
  struct Case {
    const char* config;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"configs/fig05-scripted.yaml", {"commands: unit1 6, unit2 6", "summary: cycle assembled: 3 firings"}},
      {"configs/fig08a-scripted.yaml", {"commands: arm1 6, arm2 6", "summary: cycle release_assembly: 2 firings"}},
      {"configs/fig08b-scripted.yaml", {"commands: arm1 6, arm2 6", "summary: cycle release_assembly: 2 firings"}},
      {"configs/fig10-scripted.yaml", {"commands: lathe 6, mill 6", "final marking: lathe_idle mill_idle"}},
      {"configs/fig07-vision.yaml", {"commands: arm 6, vision 3", "summary: cycle picked: 3 firings"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.config);
    const auto dir = scratch_dir();
    const auto r = run_cellnet(std::string("run '") + source_path(c.config) + "' --until-idle --log-commands --set cell=" +
                                   unique_cell(std::filesystem::path(c.config).stem().string()),
                               dir);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    for (const auto& e : c.expected) EXPECT_NE(r.out.find(e), std::string::npos) << e << "\n" << r.out;
    if (std::string(c.config).find("fig07") != std::string::npos) {
      // The camera's frames are a good, a short and a good part: the net sends the second to the reject bin.
      std::vector<std::string> bins;
      std::istringstream lines(r.out);
      std::string line;
      while (std::getline(lines, line)) {
        if (line.find(": PLACE (place ") == std::string::npos) continue;
        bins.push_back(line.substr(line.find("(place ") + 7, line.find(')') - line.find("(place ") - 7));
      }
      EXPECT_EQ(bins, (std::vector<std::string>{"place_good", "place_reject", "place_good"})) << r.out;
    }
  }
}

TEST(CliPaperCells, Fig07ValProgramsAreWhatTranslateWrites) {
  const auto dir = scratch_dir();
  for (const char* name : {"fig07_pick", "fig07_place_good", "fig07_place_reject"}) {
    SCOPED_TRACE(name);
    const std::string program = source_path(std::string("nets/programs/") + name + ".prg");
    const auto r = run_cellnet("translate '" + program + "' --to val", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The file was written from the source tree's root, so its header names the program relatively.
    std::string expected = read_all(source_path(std::string("nets/programs/") + name + ".val"));
    const std::string relative = std::string("nets/programs/") + name + ".prg";
    const auto at = expected.find(relative);
    ASSERT_NE(at, std::string::npos) << expected;
    expected.replace(at, relative.size(), program);
    EXPECT_EQ(r.out, expected)
        << "regenerate it: cellnet translate nets/programs/" << name << ".prg --to val -o nets/programs/" << name
        << ".val";
  }
}

}  // namespace
}  // namespace cellnet::test
