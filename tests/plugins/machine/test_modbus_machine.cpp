// SPDX-License-Identifier: Apache-2.0
// The machine plugin's Modbus TCP backend against a real Modbus server in another process
// (modbus_lathe_server: libmodbus's server side playing the lathe and feeder of paper Fig. 3), on a port the
// server's kernel picks: the Fig. 3 cell of configs/chucking-modbus.yaml, the server killed and restarted in
// the middle of a command, exception responses, register samples, and bad mappings refused with their line.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "background_cellnet.hpp"
#include "cellnet/sim/world.hpp"
#include "live_cell.hpp"
#include "modbus_io.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"
#include "unique_cell.hpp"

namespace cellnet::test {
namespace {

using json = nlohmann::json;

/// A modbus_lathe_server process; its port is the one it reports (the kernel's pick for port 0).
class LatheServer {
 public:
  LatheServer(const std::filesystem::path& dir, const std::string& world, const std::string& name, int port = 0,
              const std::vector<std::string>& extra = {})
      : process_(arguments(world, port, extra), dir, name, false, CELLNET_MODBUS_LATHE_SERVER) {
    static const std::regex listening(R"(listening on 127\.0\.0\.1:([0-9]+))");
    std::smatch match;
    std::string out;
    if (eventually([&] { return std::regex_search(out = process_.out(), match, listening); })) port_ = std::stoi(match[1]);
  }
  /// The server's port; 0 when it did not come up.
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] std::string err() const { return process_.err(); }
  /// Kills it at once, as a power cut does (no goodbye on its connections).
  void kill() {
    process_.signal(SIGKILL);
    process_.wait(std::chrono::seconds(20));
  }

 private:
  static std::vector<std::string> arguments(const std::string& world, int port, const std::vector<std::string>& extra) {
    std::vector<std::string> args{"--world", world, "--port", std::to_string(port)};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  BackgroundCellnet process_;
  int port_ = 0;
};

sim::WorldState station(const std::string& world) {
  std::string error;
  const sim::World w = sim::World::attach({{"cell", world}}, error);
  return w.attached() ? w.snapshot() : sim::WorldState{};
}

/// Removes the server's world whatever the test's outcome.
struct WorldCleanup {
  std::string name;
  ~WorldCleanup() { sim::remove_world(name); }
};

TEST(ModbusMachine, Fig03CellRunsEveryFeederPartThroughTheLatheOverModbus) {
  const auto dir = scratch_dir();
  const WorldCleanup world{unique_cell("mb-station")};
  LatheServer server(dir, world.name, "server", 0, {"--parts", "2", "--chuck-s", "0.2", "--cycle-s", "0.5"});
  ASSERT_NE(server.port(), 0) << server.err();
  const std::string port = std::to_string(server.port());
  const auto r = run_cellnet("run " + source_path("configs/chucking-modbus.yaml") + " --until-idle --set cell=" +
                                 unique_cell("mb-chuck") + " --set devices.lathe.params.modbus.port=" + port +
                                 " --set devices.feeder.params.modbus.port=" + port +
                                 // A server starved of the CPU on a loaded machine is no lost link.
                                 " --set devices.lathe.params.modbus.timeout_s=3 --set devices.feeder.params.modbus.timeout_s=3",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // Per part: begin_loading, the five steps of the Loading path, end_loading, end_machining.
  EXPECT_NE(r.out.find("16 firings, commands: arm 6, hand 2, lathe 4, alarms: 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final marking: robot_idle machine_idle"), std::string::npos) << r.out;
  const sim::WorldState s = station(world.name);
  EXPECT_EQ(s.feeder_parts, 0U);
  EXPECT_EQ(s.machined, 2U) << "the server's lathe machined both parts";
}

// RUN waits for a 60 s cycle; the server dies in the middle of it. The command fails with the Modbus error,
// link_lost rises, and once the server is back the net chucks again through the same device.
constexpr const char* RELINK_NET = R"(net: relink
places:
  - {id: ready, tokens: 1}
  - id: chuck
    action: {device: lathe, command: CHUCK, timeout: 600}
  - id: machining
    action: {device: lathe, command: RUN, timeout: 600}
  - machined
  - waiting_for_link
  - id: rechuck
    action: {device: lathe, command: CHUCK, timeout: 600}
  - recovered
transitions:
  - {id: go, in: [ready], out: [chuck], permissive: [start]}
  - {id: chucked, in: [chuck], out: [machining]}
  - {id: end, in: [machining], out: [machined]}
  - {id: lost, in: [machining], out: [waiting_for_link], permissive: ["failed:machining", lathe.link_lost]}
  - {id: relinked, in: [waiting_for_link], out: [rechuck], inhibitive: [lathe.link_lost]}
  - {id: rechucked, in: [rechuck], out: [recovered]}
)";

std::string lathe_cell(const std::string& cell, int port, const std::string& extra_params) {
  return "cell: " + cell + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
         "/lib]\ndevices:\n  - name: lathe\n    plugin: machine\n    params:\n      io: modbus\n      model: lathe\n"
         "      modbus.port: " + std::to_string(port) +
         "\n      modbus.poll_s: 0.02\n      modbus.timeout_s: 3\n      modbus.backoff_s: 0.05\n      modbus.backoff_max_s: 0.5\n"
         "      wait_limit_s: 600\n      map.chuck_close: coil 3\n      map.cycle_start: coil 4\n"
         "      map.chuck_closed: input 5\n      map.chuck_open: input 6\n      map.cycle_done: input 9\n"
         "      map.spindle_rpm: register 0\n" + extra_params;
}

bool marked(const json& status, const std::string& place) {
  return status.contains("marking") && status["marking"].value(place, 0) > 0;
}

TEST(ModbusMachine, AServerKilledMidCommandFailsItWithTheModbusErrorAndTheDeviceReconnects) {
  const auto dir = scratch_dir();
  const WorldCleanup world{unique_cell("mb-relink")};
  auto server = std::make_unique<LatheServer>(dir, world.name, "server1", 0,
                                              std::vector<std::string>{"--chuck-s", "0.2", "--cycle-s", "60"});
  const int port = server->port();
  ASSERT_NE(port, 0) << server->err();
  const std::string cell = unique_cell_name();
  write_file(dir, "net.yaml", RELINK_NET);
  write_file(dir, "cell.yaml", lathe_cell(cell, port, ""));
  const pid_t cell_pid = start_cell(dir);
  ASSERT_TRUE(eventually([&] { return cell_socket_exists(cell); })) << read_all(dir / "run.err");
  BackgroundCellnet tracer({"trace", cell, "--json"}, dir, "tracer");
  ASSERT_TRUE(eventually([&] { return tracer.err().find("trace: following") != std::string::npos; })) << tracer.err();
  ASSERT_EQ(run_cellnet("signal " + cell + " start=1", dir).exit_code, 0);

  // Mid-command: RUN is running and the spindle turns (the input register read as a sample).
  const auto spinning = [&] {
    std::istringstream lines(tracer.out());
    for (std::string line; std::getline(lines, line);) {
      const json e = json::parse(line, nullptr, false);
      if (e.is_object() && e.value("type", "") == "sample" && e.value("sample", "") == "spindle_rpm" &&
          e["values"] == json::array({1200.0}))
        return true;
    }
    return false;
  };
  ASSERT_TRUE(eventually(spinning)) << tracer.out() << read_all(dir / "run.log");
  EXPECT_TRUE(marked(wait_for_status(cell, dir, [](const json& s) { return marked(s, "machining"); }), "machining"));

  server->kill();
  const json lost = wait_for_status(cell, dir, [](const json& s) { return marked(s, "waiting_for_link"); });
  EXPECT_TRUE(marked(lost, "waiting_for_link")) << lost.dump() << read_all(dir / "run.log");
  std::string reason;
  for (const auto& alarm : lost.value("alarms", json::array())) {
    if (alarm.value("name", "") == "failed:machining") reason = alarm.value("message", "");
  }
  EXPECT_NE(reason.find("RUN: Modbus 127.0.0.1:" + std::to_string(port) + ": "), std::string::npos) << lost.dump();

  server = std::make_unique<LatheServer>(dir, world.name, "server2", port,
                                         std::vector<std::string>{"--chuck-s", "0.2", "--cycle-s", "60"});
  ASSERT_EQ(server->port(), port) << server->err();
  const json back = wait_for_status(cell, dir, [](const json& s) { return marked(s, "recovered"); });
  EXPECT_TRUE(marked(back, "recovered")) << back.dump() << read_all(dir / "run.log");
  EXPECT_EQ(stop_cell(cell_pid), 0) << read_all(dir / "run.err");

  // link_lost rose with the failure and fell with the reconnection, in that order.
  std::vector<bool> link_lost;
  std::istringstream lines(tracer.out());
  for (std::string line; std::getline(lines, line);) {
    const json e = json::parse(line, nullptr, false);
    if (e.is_object() && e.value("type", "") == "signal" && e.value("signal", "") == "lathe.link_lost")
      link_lost.push_back(e["value"].get<bool>());
  }
  // (A first 0, the link up at start, may come before the tracer followed or be no change at all.)
  while (!link_lost.empty() && !link_lost.front()) link_lost.erase(link_lost.begin());
  EXPECT_EQ(link_lost, (std::vector<bool>{true, false})) << tracer.out();
}

/// Runs the lathe's `command` once, to idle, against the server on `port`: the net ends in `refused` on
/// failed:work (and the gates `also`), in `ended` when the command is done.
CommandResult run_one_command(const std::filesystem::path& dir, int port, const std::string& command,
                              const std::string& also, const std::string& extra_params) {
  write_file(dir, "net.yaml",
             "net: one_command\nplaces:\n  - {id: ready, tokens: 1}\n  - id: work\n"
             "    action: {device: lathe, command: " + command + ", timeout: 60}\n  - ended\n  - refused\n"
             "transitions:\n  - {id: go, in: [ready], out: [work]}\n"
             "  - {id: done, in: [work], out: [ended]}\n"
             "  - {id: no, in: [work], out: [refused], permissive: [\"failed:work\"" + also + "]}\n");
  write_file(dir, "cell.yaml", lathe_cell(unique_cell("mb-one"), port, extra_params));
  auto r = run_cellnet("run cell.yaml --until-idle", dir);
  r.out += r.err;  // the device's log lines, on whichever stream its level goes to
  return r;
}

TEST(ModbusMachine, AnExceptionResponseFailsTheCommandWithTheModbusErrorText) {
  const auto dir = scratch_dir();
  const WorldCleanup world{unique_cell("mb-exception")};
  LatheServer server(dir, world.name, "server");
  ASSERT_NE(server.port(), 0) << server.err();
  // The server's coils end at 15: coil 40 is answered with an exception.
  const auto r = run_one_command(dir, server.port(), "CLAMP", ", lathe.link_lost",
                                 "      map.clamp: coil 40\n      command.CLAMP: \"clamp=1; wait chuck_closed\"\n");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("final marking: refused"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CLAMP: Modbus 127.0.0.1:" + std::to_string(server.port()) +
                       ": writing coil 40 (clamp): Illegal data address"),
            std::string::npos)
      << r.out;
}

TEST(ModbusMachine, ACommandStartedWhileNoServerAnswersFailsWithTheConnectionError) {
  const auto dir = scratch_dir();
  const WorldCleanup world{unique_cell("mb-none")};
  int port = 0;
  {
    // A port that was free a moment ago and has no listener now.
    LatheServer server(dir, world.name, "server");
    port = server.port();
    ASSERT_NE(port, 0) << server.err();
    server.kill();
  }
  const auto r = run_one_command(dir, port, "CHUCK", "", "");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("final marking: refused"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CHUCK: the Modbus link is down: Modbus 127.0.0.1:" + std::to_string(port) +
                       ": Connection refused"),
            std::string::npos)
      << r.out;
}

TEST(ModbusMachine, RegistersAreReadAndAWrittenCoilActsOnTheServer) {
  const auto dir = scratch_dir();
  const WorldCleanup world{unique_cell("mb-io")};
  LatheServer server(dir, world.name, "server", 0, {"--parts", "3", "--chuck-s", "0.1"});
  ASSERT_NE(server.port(), 0) << server.err();
  machine::ModbusLink link;
  link.port = server.port();
  link.timeout_s = 3;  // a starved server is no lost link
  link.poll_s = 0.01;
  using Table = machine::ModbusPoint::Table;
  machine::ModbusIo sut(link, {{"chuck_close", {Table::COIL, 3}},
                               {"chuck_closed", {Table::DISCRETE_INPUT, 5}},
                               {"part_ready", {Table::DISCRETE_INPUT, 10}},
                               {"feeder_parts", {Table::HOLDING_REGISTER, 1}}});
  sut.start();
  ASSERT_TRUE(sut.link().up) << sut.link().error;
  EXPECT_EQ(sut.inputs(), (std::vector<std::string>{"chuck_closed", "part_ready"}));
  EXPECT_EQ(sut.outputs(), std::vector<std::string>{"chuck_close"});
  EXPECT_EQ(sut.input("part_ready"), true);
  EXPECT_EQ(sut.registers().at("feeder_parts"), 3.0);
  ASSERT_TRUE(sut.set_output("chuck_close", true));
  EXPECT_FALSE(sut.set_output("chuck_closed", true)) << "an input is no output";
  EXPECT_TRUE(eventually([&] { return sut.settled() && sut.input("chuck_closed") == true; })) << sut.link().error;
  // Closing the jaws took a raw part from the server's feeder.
  EXPECT_TRUE(eventually([&] { return sut.registers().at("feeder_parts") == 2.0; }));
}

TEST(ModbusMachine, AMappingReadBeyondTheServersTablesIsAFaultWithTheExceptionText) {
  const auto dir = scratch_dir();
  const WorldCleanup world{unique_cell("mb-beyond")};
  LatheServer server(dir, world.name, "server");
  ASSERT_NE(server.port(), 0) << server.err();
  machine::ModbusLink link;
  link.port = server.port();
  link.timeout_s = 3;  // a starved server is no lost link
  machine::ModbusIo sut(link, {{"ghost", {machine::ModbusPoint::Table::DISCRETE_INPUT, 200}}});
  sut.start();
  const machine::LinkState state = sut.link();
  EXPECT_FALSE(state.up);
  EXPECT_EQ(state.faults, 1U);
  EXPECT_NE(state.error.find("reading input 200 (ghost): Illegal data address"), std::string::npos) << state.error;
}

TEST(ModbusMachine, AMappingParsesTheFourTablesAndRefusesAnythingElse) {
  std::string error;
  const auto coil = machine::parse_modbus_point("coil 3", error);
  ASSERT_TRUE(coil);
  EXPECT_EQ(coil->table, machine::ModbusPoint::Table::COIL);
  EXPECT_EQ(coil->address, 3);
  EXPECT_EQ(machine::parse_modbus_point("input 5", error)->table, machine::ModbusPoint::Table::DISCRETE_INPUT);
  EXPECT_EQ(machine::parse_modbus_point("holding 65535", error)->address, 65535);
  EXPECT_EQ(machine::parse_modbus_point("register  0", error)->table, machine::ModbusPoint::Table::INPUT_REGISTER);
  for (const char* bad : {"coil", "coil -1", "coil 65536", "coil 3x", "coyl 3", "", "input five"}) {
    EXPECT_FALSE(machine::parse_modbus_point(bad, error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

/// Runs a cell whose lathe has `params` (indented YAML lines) and returns its result; nothing listens.
CommandResult refused_cell(const std::filesystem::path& dir, const std::string& params) {
  write_file(dir, "net.yaml", RELINK_NET);
  write_file(dir, "cell.yaml",
             "cell: " + unique_cell("mb-bad") + "\nnet: net.yaml\nplugin_dirs: [" + std::string(CELLNET_BINARY_DIR) +
                 "/lib]\ndevices:\n  - name: lathe\n    plugin: machine\n    params:\n      io: modbus\n" + params);
  return run_cellnet("run cell.yaml --until-idle", dir);
}

TEST(ModbusMachine, ABadMappingIsRefusedAtItsLineAndColumn) {
  const auto dir = scratch_dir();
  auto r = refused_cell(dir, "      map.chuck_close: coil 3\n      map.chuck_closed: coyl 5\n");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cell.yaml:10:7: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("parameter 'map.chuck_closed': 'coyl 5' must be `coil N`"), std::string::npos) << r.err;

  r = refused_cell(dir, "      map.chuck_close: coil 70000\n");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cell.yaml:9:7: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the address must be a whole number from 0 to 65535"), std::string::npos) << r.err;

  r = refused_cell(dir, "      map.chuck_close: coil 3\n      command.CLAMP: \"chuck_close=1; wait clamped\"\n");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cell.yaml:10:7: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("parameter 'command.CLAMP': the machine has no input 'clamped' (map it: map.clamped: \"input N\")"),
            std::string::npos)
      << r.err;

  r = refused_cell(dir, "      modbus.port: 1502\n");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("io modbus needs the machine's I/O mapped"), std::string::npos) << r.err;

  // The model's commands over Modbus need their I/O mapped too; the refusal names what is missing.
  r = refused_cell(dir, "      model: lathe\n      map.chuck_close: coil 3\n");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("the machine has no input 'chuck_closed' (map it: map.chuck_closed: \"input N\")"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace cellnet::test
