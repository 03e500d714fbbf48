// SPDX-License-Identifier: Apache-2.0
// `cellnet trace`, `cellnet replay` and breakpoints against real cells: real processes, real shared memory,
// the timer plugin as a real .so.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "background_cellnet.hpp"
#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "run_command.hpp"

namespace cellnet::test {
namespace {

using nlohmann::json;

/// A token runs idle -> work (timer) -> rest (timer2) -> idle once per unit of fuel: 3 firings per round.
std::string loop_net(int fuel, const std::string& gate = "", const std::string& interval = "0.0") {
  return "net: loop\nplaces:\n  - {id: idle, tokens: 1}\n  - {id: fuel, tokens: " + std::to_string(fuel) +
         ", capacity: " + std::to_string(fuel) +
         "}\n  - id: work\n    action: {device: timer, command: wait, params: {interval: " + interval +
         "}}\n  - id: rest\n    action: {device: timer2, command: wait, params: {interval: " + interval +
         "}}\ntransitions:\n  - {id: go, in: [idle, fuel], out: [work]" +
         (gate.empty() ? "" : ", permissive: [" + gate + "]") +
         "}\n  - {id: half, in: [work], out: [rest]}\n  - {id: back, in: [rest], out: [idle]}\n";
}

/// The firings of one round of the loop, in order.
const char* const ROUND[] = {"go", "half", "back"};

std::string cell_name(const std::string& what) {
  return "t" + std::to_string(getpid()) + "-" + what;
}

/// Writes net.yaml and cell.yaml for the loop; returns the cell name.
std::string write_loop_cell(const std::filesystem::path& dir, const std::string& what, int fuel,
                            bool autostart, bool allow_breakpoints = false, const std::string& gate = "",
                            const std::string& interval = "0.0") {
  write_file(dir, "net.yaml", loop_net(fuel, gate, interval));
  const std::string cell = cell_name(what);
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: timer, plugin: timer}\n  - {name: timer2, plugin: timer}\n"
                 "limits: {step_period_s: 0.001, heartbeat_s: 2.0}\nautostart: " +
                 (autostart ? "true" : "false") +
                 "\nallow_breakpoints: " + (allow_breakpoints ? "true" : "false") + "\n");
  return cell;
}

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out.push_back(json::parse(line));
  }
  return out;
}

std::vector<std::string> fired(const std::vector<json>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) {
    if (e["type"] == "fire") out.push_back(e["transition"]);
  }
  return out;
}

/// Waits until `cellnet status CELL` answers (devices attached, engine loop running).
bool cell_up(const std::string& cell, const std::filesystem::path& dir) {
  return eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; },
                    std::chrono::seconds(60));
}

std::uint64_t firings_of(const std::string& cell, const std::filesystem::path& dir) {
  const auto r = run_cellnet("status " + cell + " --json", dir);
  if (r.exit_code != 0) return 0;
  return json::parse(r.out)["firings"].get<std::uint64_t>();
}

/// Waits until the cell has fired `firings` times, then stops it in order (SIGTERM); its exit code, or -2
/// when the firings never came.
int finish_cell(BackgroundCellnet& run, const std::string& cell, const std::filesystem::path& dir,
                std::uint64_t firings) {
  const bool reached =
      eventually([&] { return firings_of(cell, dir) >= firings; }, std::chrono::seconds(120));
  run.signal(SIGTERM);
  const int rc = run.wait();
  return reached ? rc : -2;
}

TEST(CliTrace, NoSuchCellExitsFive) {
  const auto dir = scratch_dir();
  const auto r = run_cellnet("trace " + cell_name("none"), dir);
  EXPECT_EQ(r.exit_code, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("no running cell"), std::string::npos) << r.err;
}

TEST(CliTrace, TheTraceRingKeepsAsManyEventsAsTheCellFileSays) {
  const auto dir = scratch_dir();
  const std::string cell = write_loop_cell(dir, "ring", 3, false);
  write_file(dir, "cell.yaml", read_all(dir / "cell.yaml") + "trace: {ring_events: 64}\n");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; })) << run.err();
  auto segment = ipc::CellSegment::attach(ipc::segment_name(cell), ipc::SegmentAccess::READ_ONLY);
  ASSERT_TRUE(segment.ok()) << segment.error().message;
  EXPECT_EQ(segment.value().layout().trace.capacity(), 64U);
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.err();
}

TEST(CliTrace, TracerSeesEveryFiringCommandAndStatusOfARunningCell) {
  const auto dir = scratch_dir();
  const std::string cell = write_loop_cell(dir, "sees", 20, false, false, "start");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  BackgroundCellnet tracer({"trace", cell, "--json"}, dir, "tracer");
  BackgroundCellnet text({"trace", cell}, dir, "text");
  BackgroundCellnet by_device({"trace", cell, "--device", "timer2"}, dir, "device");
  for (auto* t : {&tracer, &text, &by_device}) {
    ASSERT_TRUE(eventually([&] { return t->err().find("trace: following") != std::string::npos; }))
        << t->err();
  }
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  ASSERT_EQ(finish_cell(run, cell, dir, 60), 0) << run.out() << run.err();
  ASSERT_EQ(tracer.wait(), 0) << tracer.err();
  ASSERT_EQ(text.wait(), 0) << text.err();
  ASSERT_EQ(by_device.wait(), 0) << by_device.err();
  const auto events = json_lines(tracer.out());
  const auto names = fired(events);
  ASSERT_EQ(names.size(), 60U) << tracer.out();
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], ROUND[i % 3]);
  std::size_t commands = 0, statuses = 0, markings = 0;
  for (const auto& e : events) {
    if (e["type"] == "command") ++commands;
    if (e["type"] == "status") ++statuses;
    if (e["type"] == "marking") ++markings;
  }
  EXPECT_EQ(commands, 40U);
  EXPECT_EQ(statuses, 40U);
  EXPECT_EQ(markings, 60U);
  // The marking the tracer follows ends where the supervisor says the net ended.
  json last_marking;
  for (const auto& e : events) {
    if (e["type"] == "marking") last_marking = e["marked"];
  }
  EXPECT_EQ(last_marking, json({{"idle", 1}})) << last_marking;
  EXPECT_EQ(events.back()["type"], "end");
  EXPECT_EQ(events.back()["reason"], "cell stopped");
  EXPECT_EQ(events.back()["lost"], 0);
  EXPECT_NE(text.out().find("fire     go (#1)"), std::string::npos) << text.out();
  EXPECT_NE(text.out().find("command  work -> timer wait"), std::string::npos) << text.out();
  // The device filter keeps timer2's commands and statuses only.
  EXPECT_EQ(by_device.out().find("work"), std::string::npos) << by_device.out();
  EXPECT_NE(by_device.out().find("command  rest -> timer2 wait"), std::string::npos) << by_device.out();
  EXPECT_EQ(by_device.out().find("fire "), std::string::npos) << by_device.out();
}

/// A scripted arm whose first GRASP fails with `reason`; the net has no failed:grasp branch (an unhandled
/// alarm). `params` go to the arm too.
std::string write_failing_cell(const std::filesystem::path& dir, const std::string& what,
                               const std::string& reason, bool autostart, const std::string& params = "") {
  write_file(dir, "net.yaml", R"(net: failing
places:
  - {id: idle, tokens: 1}
  - id: grasp
    action: {device: arm, command: GRASP}
  - done
transitions:
  - {id: go, in: [idle], out: [grasp], permissive: [start]}
  - {id: grasped, in: [grasp], out: [done]}
)");
  const std::string cell = cell_name(what);
  write_file(dir, "cell.yaml",
             "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - {name: arm, plugin: scripted, params: {duration: 0.05, fail.GRASP: 1, "
                 "fail_reason.GRASP: '" +
                 reason + "'" + params + "}}\nautostart: " + (autostart ? "true" : "false") + "\n");
  return cell;
}

TEST(CliTrace, AFailedCommandsReasonIsInTheTraceAndInTheStatusAlarm) {
  const auto dir = scratch_dir();
  const std::string reason =
      "gripper jammed: no part between the jaws after 3 tries, at station A (\xC3\xA9tage 2)";
  const std::string cell = write_failing_cell(dir, "reason", reason, false);
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  BackgroundCellnet tracer({"trace", cell, "--json"}, dir, "tracer");
  ASSERT_TRUE(eventually([&] { return tracer.err().find("trace: following") != std::string::npos; }))
      << tracer.err();
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  json status;
  ASSERT_TRUE(eventually([&] {
    const auto r = run_cellnet("status " + cell + " --json", dir);
    if (r.exit_code == 0) status = json::parse(r.out);
    return r.exit_code == 0 && !status["alarms"].empty();
  })) << run.out()
      << run.err();
  EXPECT_EQ(status["alarms"], json::array({{{"name", "failed:grasp"}, {"message", reason}, {"handled", false}}}))
      << status.dump();
  const json device_counters{
      {"signals_dropped", 0}, {"samples_dropped", 0}, {"malformed_frames", 0}, {"refused_messages", 0}};
  json cell_counters = device_counters;
  cell_counters["log_lines_dropped"] = 0;
  EXPECT_EQ(status["counters"], cell_counters) << status.dump();
  EXPECT_EQ(status["devices"][0]["counters"], device_counters) << "one device: its counters are the cell's";
  run.signal(SIGTERM);
  ASSERT_EQ(run.wait(), 0) << run.out() << run.err();
  ASSERT_EQ(tracer.wait(), 0) << tracer.err();
  std::vector<json> statuses;
  for (const auto& e : json_lines(tracer.out())) {
    if (e["type"] == "status") statuses.push_back(e);
  }
  ASSERT_EQ(statuses.size(), 1U) << tracer.out();
  EXPECT_EQ(statuses[0]["status"], "failed");
  EXPECT_EQ(statuses[0]["place"], "grasp");
  EXPECT_EQ(statuses[0]["message"], reason) << tracer.out();
  EXPECT_NE(run.out().find("ALARM failed:grasp (place grasp, reason: " + reason + ")"), std::string::npos)
      << run.out();
}

TEST(CliRunCounters, ASignalTooLongForTheWireIsCountedInStatusAndWarnedOfInTheLog) {
  const auto dir = scratch_dir();
  const std::string long_name(300, 's');  // more than a signal's name may hold on the wire
  const std::string cell = write_failing_cell(dir, "counted", "unused", false, ", set." + long_name + ": 0");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  json status;
  ASSERT_TRUE(eventually([&] {
    const auto r = run_cellnet("status " + cell + " --json", dir);
    if (r.exit_code == 0) status = json::parse(r.out);
    return r.exit_code == 0 && status["counters"]["signals_dropped"] == 1;
  })) << status.dump();
  EXPECT_EQ(status["devices"][0]["counters"]["signals_dropped"], 1) << status.dump();
  EXPECT_EQ(status["counters"]["refused_messages"], 0) << status.dump();
  ASSERT_TRUE(eventually([&] {
    return run.out().find("warning: device arm: 1 signals") != std::string::npos;
  })) << run.out();
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0) << run.out() << run.err();
}

TEST(CliTrace, TheSummaryNamesTheReasonOfAnUnhandledFailure) {
  const auto dir = scratch_dir();
  write_failing_cell(dir, "summary", "gripper jammed", true);
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("summary: unhandled alarm: failed:grasp (reason: gripper jammed)"), std::string::npos)
      << r.out;
}

TEST(CliTrace, TracersAttachingAndLeavingUnderLoadDoNotChangeTheCell) {
  const auto dir = scratch_dir();
  const int fuel = 1000;
  // 2 ms actions: about 2500 events/s, which a recorder keeps up with even under the sanitizers on a loaded
  // machine (with no wait at all it lags, and says so with a "lost" count).
  const std::string cell = write_loop_cell(dir, "load", fuel, false, false, "start", "0.002");
  // Once without tracers, for the reference.
  std::string reference;
  {
    BackgroundCellnet run({"run", "cell.yaml"}, dir, "alone");
    ASSERT_TRUE(cell_up(cell, dir)) << run.err();
    ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
    ASSERT_EQ(finish_cell(run, cell, dir, 3 * fuel), 0) << run.err();
    reference = run.out();
  }
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  BackgroundCellnet recorder({"trace", cell, "--json", "--record", "run.rec"}, dir, "recorder");
  ASSERT_TRUE(eventually([&] { return recorder.out().find("\"type\":\"device\"") != std::string::npos; }));
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  // Tracers come and go while the cell fires.
  int churned = 0;
  // At least three groups, while the cell fires (on a fast machine it may be done before the last).
  while (churned < 3 || (firings_of(cell, dir) < 3 * fuel && churned < 12)) {
    std::vector<std::unique_ptr<BackgroundCellnet>> group;
    for (int i = 0; i < 3; ++i) {
      std::vector<std::string> args = {"trace", cell};
      if (i == 1) args.push_back("--json");
      if (i == 2) args.insert(args.end(), {"--place", "work"});
      group.push_back(
          std::make_unique<BackgroundCellnet>(args, dir, "churn" + std::to_string(churned * 3 + i)));
    }
    for (auto& t : group) {
      // Interrupted once it follows the cell (or has found it gone), not while the program is still starting.
      eventually([&] {
        return t->err().find("trace: following") != std::string::npos ||
               t->wait(std::chrono::milliseconds(1)) >= 0;
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (auto& t : group) {
      t->signal(SIGINT);
      const int rc = t->wait();
      // A tracer that came too late finds no cell (5); one that ran leaves in order (0).
      EXPECT_TRUE(rc == 0 || rc == 5) << rc << t->err();
    }
    ++churned;
  }
  ASSERT_EQ(finish_cell(run, cell, dir, 3 * fuel), 0) << run.err();
  ASSERT_EQ(recorder.wait(), 0) << recorder.err();
  EXPECT_GT(churned, 0);
  // "N firings" and the final marking of the supervisor's summary.
  auto summary = [](const std::string& log) {
    const auto at = log.find("summary: cell ");
    const auto final_marking = log.find("final marking:", at);
    if (at == std::string::npos || final_marking == std::string::npos) return std::string("(no summary)");
    const auto comma = log.find(", ", at) + 2;
    return log.substr(comma, log.find(" firings", comma) - comma) + "|" +
           log.substr(final_marking, log.find('\n', final_marking) - final_marking);
  };
  EXPECT_EQ(summary(run.out()), summary(reference)) << run.out() << reference;
  EXPECT_EQ(summary(run.out()), std::to_string(3 * fuel) + "|final marking: idle");
  // What the recorder saw is the cell's firing order, with gaps only where it says it lost events: whether a
  // reader keeps up with the cell depends on the machine's load, which is no property of the cell.
  const auto recorded = json_lines(recorder.out());
  ASSERT_FALSE(recorded.empty());
  std::vector<json> firings;
  for (const auto& e : recorded) {
    if (e["type"] == "fire") firings.push_back(e);
  }
  ASSERT_FALSE(firings.empty());
  const std::uint64_t first_seq = firings.front()["seq"].get<std::uint64_t>();
  std::size_t offset = 0;  // the place in ROUND of the first firing the recorder saw
  while (offset < 3 && firings.front()["transition"] != ROUND[offset]) ++offset;
  ASSERT_LT(offset, 3U) << firings.front().dump();
  for (std::size_t i = 1; i < firings.size(); ++i) {
    const std::uint64_t seq = firings[i]["seq"].get<std::uint64_t>();
    ASSERT_GT(seq, firings[i - 1]["seq"].get<std::uint64_t>()) << firings[i].dump();
    ASSERT_EQ(firings[i]["transition"], ROUND[(offset + seq - first_seq) % 3]) << firings[i].dump();
  }
  if (recorded.back()["lost"] == 0) {
    EXPECT_EQ(firings.size(), static_cast<std::size_t>(3 * fuel));
  }
}

TEST(CliTrace, AStalledTracerReportsHowManyEventsItLost) {
  const auto dir = scratch_dir();
  // 2 ms actions: a stalled tracer is lapped within seconds, and once it runs again it catches up (with no
  // wait at all a tracer under the sanitizers is slower than the cell, and is lapped again and again).
  const std::string cell = write_loop_cell(dir, "lost", 1000000, true, false, "", "0.002");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  BackgroundCellnet tracer({"trace", cell, "--json"}, dir, "tracer");
  ASSERT_TRUE(eventually([&] { return tracer.out().find("\"type\":\"fire\"") != std::string::npos; }));
  tracer.signal(SIGSTOP);
  // The ring holds 4096 events, about 11 per round of 3 firings: 3000 more firings lap a stalled reader.
  const std::uint64_t before = firings_of(cell, dir);
  ASSERT_TRUE(eventually([&] { return firings_of(cell, dir) > before + 3000; }, std::chrono::seconds(120)));
  tracer.signal(SIGCONT);
  // The cell goes on firing until the tracer, having asked for the marking anew, shows one again.
  ASSERT_TRUE(eventually(
      [&] {
        const std::string out = tracer.out();
        const auto lost_at = out.find("\"type\":\"lost\"");
        return lost_at != std::string::npos && out.find("\"type\":\"marking\"", lost_at) != std::string::npos;
      },
      std::chrono::seconds(60)))
      << tracer.err();
  run.signal(SIGTERM);
  ASSERT_EQ(run.wait(), 0) << run.err();
  ASSERT_EQ(tracer.wait(), 0) << tracer.err();
  const auto events = json_lines(tracer.out());
  std::uint64_t lost = 0;
  std::int64_t previous_n = -1;
  std::uint64_t pending_loss = 0;
  bool marking_after_loss = false;
  for (const auto& e : events) {
    if (e["type"] == "lost") {
      pending_loss += e["count"].get<std::uint64_t>();
      lost += e["count"].get<std::uint64_t>();
      continue;
    }
    if (e["type"] == "marking") {
      // The loop holds exactly one token in idle, work or rest: a marking followed wrongly across the loss
      // (instead of asked anew) would show none or two.
      const auto& marked = e["marked"];
      EXPECT_EQ(marked.contains("idle") + marked.contains("work") + marked.contains("rest"), 1) << e.dump();
      if (lost > 0) marking_after_loss = true;
    }
    if (!e.contains("n")) continue;
    const auto n = e["n"].get<std::int64_t>();
    if (e["type"] == "marking") continue;       // shares its firing's number
    if (previous_n < 0 && pending_loss == 0) {  // the first event read: where the tracer started
      previous_n = n;
      continue;
    }
    // Every gap in the event numbers is exactly the loss reported before it: nothing is lost silently.
    ASSERT_EQ(static_cast<std::uint64_t>(n - previous_n - 1), pending_loss) << "at event " << n;
    pending_loss = 0;
    previous_n = n;
  }
  EXPECT_GT(lost, 0U);
  EXPECT_TRUE(marking_after_loss);
  EXPECT_EQ(events.back()["type"], "end");
  EXPECT_EQ(events.back()["lost"].get<std::uint64_t>(), lost);
  EXPECT_NE(tracer.err().find(std::to_string(lost) + " lost"), std::string::npos) << tracer.err();
}

TEST(CliReplay, ARecordReplaysTheSameAgainstItsNetAndDiffersAtTheRightFiringAgainstAChangedOne) {
  const auto dir = scratch_dir();
  const std::string cell = write_loop_cell(dir, "replay", 10, false, false, "start");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  BackgroundCellnet recorder({"trace", cell, "--record", "run.rec", "--chrome", "run.json"}, dir, "recorder");
  ASSERT_TRUE(eventually([&] {
    return read_all(dir / "run.rec").find("\"type\":\"device\"") != std::string::npos;
  })) << recorder.err();
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  ASSERT_EQ(finish_cell(run, cell, dir, 30), 0) << run.err();
  ASSERT_EQ(recorder.wait(), 0) << recorder.err();

  const auto header = json::parse(read_all(dir / "run.rec").substr(0, read_all(dir / "run.rec").find('\n')));
  EXPECT_EQ(header["format"], "cellnet-record");
  EXPECT_EQ(header["from_start"], true);
  EXPECT_EQ(header["net_hash"].get<std::string>().rfind("fnv1a64:", 0), 0U);

  const auto same = run_cellnet("replay run.rec", dir);
  EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("30 firings replayed"), std::string::npos) << same.out;
  EXPECT_NE(same.out.find("same firing sequence"), std::string::npos) << same.out;

  // With 4 units of fuel instead of 10 the net stops after 12 firings: firing 13 is where they part.
  write_file(dir, "changed.yaml", loop_net(4, "start"));
  const auto changed = run_cellnet("replay run.rec --net changed.yaml", dir);
  EXPECT_EQ(changed.exit_code, 4) << changed.out << changed.err;
  EXPECT_NE(changed.out.find("differs at firing 13"), std::string::npos) << changed.out;
  EXPECT_NE(changed.out.find(">> 13       go                           (none)"), std::string::npos)
      << changed.out;
  const auto as_json = run_cellnet("replay run.rec --net changed.yaml --json", dir);
  EXPECT_EQ(as_json.exit_code, 4);
  const auto j = json::parse(as_json.out);
  EXPECT_EQ(j["first_difference"]["firing"], 13);
  EXPECT_EQ(j["first_difference"]["recorded"], "go");
  EXPECT_TRUE(j["first_difference"]["replayed"].is_null());

  // A renamed transition differs at its first firing.
  std::string renamed = loop_net(10, "start");
  renamed.replace(renamed.find("id: half"), 8, "id: midway");
  write_file(dir, "renamed.yaml", renamed);
  const auto r = run_cellnet("replay run.rec --net renamed.yaml", dir);
  EXPECT_EQ(r.exit_code, 4) << r.out;
  EXPECT_NE(r.out.find("differs at firing 2"), std::string::npos) << r.out;

  // The Chrome trace parses, has a track per device and a slice per action.
  const auto chrome = json::parse(read_all(dir / "run.json"));
  std::map<std::int64_t, std::string> tracks;
  std::map<std::int64_t, int> slices;
  int start_signals = 0;
  for (const auto& e : chrome["traceEvents"]) {
    if (e["ph"] == "M" && e["name"] == "thread_name") tracks[e["tid"]] = e["args"]["name"];
    if (e["ph"] == "X") ++slices[e["tid"]];
    if (e["ph"] == "i" && e["cat"] == "signal" && e["name"] == "start=1" && e["tid"] == 3) ++start_signals;
  }
  EXPECT_EQ(start_signals, 1);  // the operator's start, on the signals track
  ASSERT_EQ(tracks.size(), 4U);  // net, timer, timer2, signals
  EXPECT_EQ(tracks[1], "timer");
  EXPECT_EQ(tracks[2], "timer2");
  EXPECT_EQ(tracks[3], "signals");
  EXPECT_EQ(slices[1], 10);
  EXPECT_EQ(slices[2], 10);
}

TEST(CliTrace, TracerFollowsAReloadAndShowsForcesAndSamples) {
  const auto dir = scratch_dir();
  write_loop_cell(dir, "follow", 5, false, false, "start");
  // timer2 is a scripted stand-in that reports each wait it ends as the sample summary.rounds.
  std::string config = read_all(dir / "cell.yaml");
  config.replace(config.find("{name: timer2, plugin: timer}"), std::strlen("{name: timer2, plugin: timer}"),
                 "{name: timer2, plugin: scripted, params: {duration: 0.01, summary.wait: rounds}}");
  write_file(dir, "cell.yaml", config);
  const std::string cell = cell_name("follow");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  BackgroundCellnet tracer({"trace", cell, "--json", "--record", "run.rec"}, dir, "tracer");
  BackgroundCellnet text({"trace", cell}, dir, "text");
  for (auto* t : {&tracer, &text}) {
    ASSERT_TRUE(eventually([&] { return t->err().find("trace: following") != std::string::npos; }))
        << t->err();
  }
  // The new net lists its places and transitions in another order and renames two transitions: every id
  // the trace carries after the reload means something else than before. (It runs out of fuel, a dead
  // marking the reload would refuse without --force.)
  write_file(dir, "next.yaml", R"(net: loop2
places:
  - {id: fuel, tokens: 5, capacity: 5}
  - id: rest
    action: {device: timer2, command: wait}
  - id: work
    action: {device: timer, command: wait, params: {interval: 0.0}}
  - {id: idle, tokens: 1}
transitions:
  - {id: back, in: [rest], out: [idle]}
  - {id: midway, in: [work], out: [rest]}
  - {id: begin, in: [idle, fuel], out: [work], permissive: [start]}
)");
  const auto reload = run_cellnet("reload " + cell + " next.yaml --force", dir);
  ASSERT_EQ(reload.exit_code, 0) << reload.out << reload.err;
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1 --force", dir).exit_code, 0);
  ASSERT_EQ(finish_cell(run, cell, dir, 15), 0) << run.out() << run.err();
  ASSERT_EQ(tracer.wait(), 0) << tracer.err();
  ASSERT_EQ(text.wait(), 0) << text.err();
  const auto events = json_lines(tracer.out());
  std::vector<json> reloads, forces, samples;
  for (const auto& e : events) {
    if (e["type"] == "reload") reloads.push_back(e);
    if (e["type"] == "force") forces.push_back(e);
    if (e["type"] == "sample") samples.push_back(e);
  }
  ASSERT_EQ(reloads.size(), 1U) << tracer.out();
  EXPECT_EQ(reloads[0]["generation"], 1);
  EXPECT_EQ(reloads[0]["places"], 4);
  EXPECT_EQ(reloads[0]["transitions"], 3);
  EXPECT_EQ(reloads[0]["old_hash"].get<std::string>().size(), 16U);
  EXPECT_NE(reloads[0]["old_hash"], reloads[0]["new_hash"]);
  EXPECT_NE(tracer.err().find("trace: following net loop2 (generation 1)"), std::string::npos)
      << tracer.err();
  // Every firing is named by the net that made it, and the marking the tracer follows is carried over by
  // name.
  const auto names = fired(events);
  ASSERT_EQ(names.size(), 15U) << tracer.out();
  for (std::size_t i = 0; i < names.size(); ++i)
    EXPECT_EQ(names[i], (std::vector<std::string>{"begin", "midway", "back"}[i % 3]));
  json last_marking;
  for (const auto& e : events) {
    if (e["type"] == "marking") last_marking = e["marked"];
  }
  EXPECT_EQ(last_marking, json({{"idle", 1}})) << tracer.out();
  ASSERT_EQ(forces.size(), 1U) << tracer.out();
  EXPECT_EQ(forces[0]["signal"], "start");
  EXPECT_EQ(forces[0]["forced"], true);
  EXPECT_EQ(forces[0]["value"], true);
  ASSERT_EQ(samples.size(), 5U) << tracer.out();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i]["device"], "timer2");
    EXPECT_EQ(samples[i]["sample"], "summary.rounds");
    EXPECT_EQ(samples[i]["values"], json::array({static_cast<double>(i + 1)}));
  }
  EXPECT_NE(text.out().find("RELOAD   generation 1: net "), std::string::npos) << text.out();
  EXPECT_NE(text.out().find("force    start forced to 1"), std::string::npos) << text.out();
  EXPECT_NE(text.out().find("sample   timer2.summary.rounds = 5"), std::string::npos) << text.out();
  // The replay swaps the reloaded net in where the cell did, and the forced gate holds as it held.
  EXPECT_EQ(reloads[0]["net"]["name"], "loop2");
  const auto replay = run_cellnet("replay run.rec", dir);
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_NE(replay.out.find("15 firings replayed"), std::string::npos) << replay.out;
  EXPECT_NE(replay.out.find("same firing sequence"), std::string::npos) << replay.out;
}

TEST(CliReplay, ARecordThatIsNotOneIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir, "bad.rec", "{\"type\":\"fire\"}\n");
  const auto r = run_cellnet("replay bad.rec", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.rec:1:1: error: not a cellnet record"), std::string::npos) << r.err;
}

TEST(CliTrace, BreakpointHoldsTheEngineUntilContinuedByEnterOrByAnotherClient) {
  const auto dir = scratch_dir();
  const std::string cell = write_loop_cell(dir, "break", 3, false, true, "start");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  BackgroundCellnet tracer({"trace", cell, "--json", "--break", "back"}, dir, "tracer", true);
  ASSERT_TRUE(eventually([&] { return tracer.err().find("breakpoint at back") != std::string::npos; }))
      << tracer.err();
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  auto held_count = [&] {
    std::size_t n = 0;
    for (std::size_t at = 0; (at = tracer.out().find("\"state\":\"held\"", at)) != std::string::npos; ++at)
      ++n;
    return n;
  };
  ASSERT_TRUE(eventually([&] { return held_count() == 1; })) << tracer.out();
  EXPECT_EQ(firings_of(cell, dir), 2U);  // go, half; held before back
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(firings_of(cell, dir), 2U);  // still held
  const auto cont = run_cellnet("trace " + cell + " --continue", dir);
  EXPECT_EQ(cont.exit_code, 0) << cont.err;
  EXPECT_NE(cont.out.find("continued at back"), std::string::npos) << cont.out;
  ASSERT_TRUE(eventually([&] { return held_count() == 2; })) << tracer.out();
  EXPECT_EQ(firings_of(cell, dir), 5U);
  ASSERT_TRUE(tracer.write_stdin("\n"));  // Enter
  ASSERT_TRUE(eventually([&] { return held_count() == 3; })) << tracer.out();
  EXPECT_EQ(firings_of(cell, dir), 8U);
  // A tracer that leaves takes its breakpoint with it and lets the held engine go.
  tracer.signal(SIGINT);
  EXPECT_EQ(tracer.wait(), 0) << tracer.err();
  ASSERT_EQ(finish_cell(run, cell, dir, 9), 0) << run.err();
  EXPECT_NE(run.out().find("9 firings"), std::string::npos) << run.out();
  const auto not_held = run_cellnet("trace " + cell + " --continue", dir);
  EXPECT_EQ(not_held.exit_code, 5);  // the cell is gone
}

TEST(CliTrace, BreakpointsAreRefusedUnlessTheCellAllowsThem) {
  const auto dir = scratch_dir();
  const std::string cell = write_loop_cell(dir, "nobreak", 3, false, false, "start");
  BackgroundCellnet run({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(cell_up(cell, dir)) << run.err();
  const auto r = run_cellnet("trace " + cell + " --break back", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("allow_breakpoints: true"), std::string::npos) << r.err;
  const auto c = run_cellnet("trace " + cell + " --continue", dir);
  EXPECT_EQ(c.exit_code, 1) << c.err;
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);
  ASSERT_EQ(finish_cell(run, cell, dir, 9), 0) << run.err();
  EXPECT_NE(run.out().find("9 firings"), std::string::npos) << run.out();
}

}  // namespace
}  // namespace cellnet::test
