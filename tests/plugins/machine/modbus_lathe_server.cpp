// SPDX-License-Identifier: Apache-2.0
// A Modbus TCP server that plays the machining station of paper Fig. 3 (the lathe with its power chuck and the
// feeder of raw parts), for the machine plugin's Modbus backend to be tested against a real server in another
// process, and for trying configs/chucking-modbus.yaml without a PLC. Built on libmodbus's server side; the
// physics are the simulation backend's own (SimLathe, SimFeeder) on a simulated world of its own.
//
//   modbus_lathe_server [--port N] [--parts N] [--world NAME] [--chuck-s S] [--cycle-s S]
//
// Port 0 (the default) lets the kernel pick a free one; the first line on stdout is `listening on
// 127.0.0.1:PORT`. Its I/O image (0-based addresses, as configs/chucking-modbus.yaml maps them):
//   coils            3 chuck_close, 4 cycle_start
//   discrete inputs  5 chuck_closed, 6 chuck_open, 7 part_in_chuck, 8 cycle_running, 9 cycle_done, 10 part_ready
//   holding regs     0 parts_machined, 1 feeder_parts
//   input regs       0 spindle_rpm (1200 while a cycle runs)
// Each table holds 16 entries: an address beyond is answered with the exception "Illegal data address".
// The world (raw parts left, parts machined) lives in /dev/shm/cellnet-world.NAME: a server killed and started
// again with the same --world goes on with the parts where they were, its chuck open (a controller restarted).
// SIGINT or SIGTERM stop it and remove the world.
#include <sys/select.h>

#include <algorithm>
#include <arpa/inet.h>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <netinet/in.h>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

#include <modbus.h>

#include "cellnet/sim/world.hpp"
#include "sim_feeder.hpp"
#include "sim_lathe.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

struct Options {
  int port = 0;
  int parts = 2;
  std::string world = "modbus-lathe";
  double chuck_s = 0.3;
  double cycle_s = 1.0;
};

struct Bit {
  int address;
  const char* name;
};
constexpr Bit COILS[] = {{3, "chuck_close"}, {4, "cycle_start"}};
constexpr Bit LATHE_INPUTS[] = {{5, "chuck_closed"}, {6, "chuck_open"}, {7, "part_in_chuck"}, {8, "cycle_running"},
                                {9, "cycle_done"}};
constexpr int FEEDER_INPUT = 10;
constexpr int TABLE_SIZE = 16;

int usage(const char* why) {
  std::fprintf(stderr, "modbus_lathe_server: %s\nusage: modbus_lathe_server [--port N] [--parts N] [--world NAME] "
                       "[--chuck-s S] [--cycle-s S]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage(("missing value after " + arg).c_str());
    const char* value = argv[++i];
    if (arg == "--port") {
      options.port = std::atoi(value);
    } else if (arg == "--parts") {
      options.parts = std::atoi(value);
    } else if (arg == "--world") {
      options.world = value;
    } else if (arg == "--chuck-s") {
      options.chuck_s = std::atof(value);
    } else if (arg == "--cycle-s") {
      options.cycle_s = std::atof(value);
    } else {
      return usage(("unknown option " + arg).c_str());
    }
  }
  if (options.port < 0 || options.port > 65535 || options.parts < 0) return usage("bad --port or --parts");

  std::string error;
  const cellnet::plugin::Params params{{"cell", options.world}, {"world.parts", "0"},
                                       {"world.feeder_parts", std::to_string(options.parts)}};
  cellnet::machine::SimLathe lathe(cellnet::sim::World::attach(params, error),
                                   cellnet::machine::LatheTimes{options.chuck_s, options.cycle_s});
  cellnet::sim::World feeder_world = cellnet::sim::World::attach(params, error);
  if (!feeder_world.attached()) {
    std::fprintf(stderr, "modbus_lathe_server: %s\n", error.c_str());
    return 1;
  }
  cellnet::machine::SimFeeder feeder(std::move(feeder_world));
  const cellnet::sim::World view = cellnet::sim::World::attach(params, error);

  modbus_t* context = modbus_new_tcp("127.0.0.1", options.port);
  modbus_mapping_t* image = modbus_mapping_new(TABLE_SIZE, TABLE_SIZE, TABLE_SIZE, TABLE_SIZE);
  const int listener = context && image ? modbus_tcp_listen(context, 8) : -1;
  if (listener < 0) {
    std::fprintf(stderr, "modbus_lathe_server: cannot listen on 127.0.0.1:%d: %s\n", options.port, modbus_strerror(errno));
    return 1;
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  getsockname(listener, reinterpret_cast<sockaddr*>(&bound), &length);
  std::printf("listening on 127.0.0.1:%d\n", ntohs(bound.sin_port));
  std::fflush(stdout);

  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGPIPE, SIG_IGN);

  const auto origin = std::chrono::steady_clock::now();
  auto physics = [&] {
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - origin).count();
    for (const Bit& coil : COILS) lathe.set_output(coil.name, image->tab_bits[coil.address] != 0);
    lathe.step(now);
    feeder.step(now);
    for (const Bit& input : LATHE_INPUTS) image->tab_input_bits[input.address] = lathe.input(input.name).value_or(false);
    image->tab_input_bits[FEEDER_INPUT] = feeder.input("part_ready").value_or(false);
    image->tab_input_registers[0] = lathe.input("cycle_running").value_or(false) ? 1200 : 0;
    const auto world = view.snapshot();
    image->tab_registers[0] = static_cast<std::uint16_t>(world.machined);
    image->tab_registers[1] = static_cast<std::uint16_t>(world.feeder_parts);
  };

  std::vector<int> clients;
  std::uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
  while (g_stop == 0) {
    fd_set readable;
    FD_ZERO(&readable);
    FD_SET(listener, &readable);
    int highest = listener;
    for (const int c : clients) {
      FD_SET(c, &readable);
      highest = std::max(highest, c);
    }
    timeval tick{0, 5000};  // the physics advance every 5 ms, with or without requests
    const int ready = select(highest + 1, &readable, nullptr, nullptr, &tick);
    physics();
    if (ready <= 0) continue;
    if (FD_ISSET(listener, &readable)) {
      sockaddr_in peer{};
      socklen_t peer_length = sizeof peer;
      const int client = accept(listener, reinterpret_cast<sockaddr*>(&peer), &peer_length);
      if (client >= 0) clients.push_back(client);
    }
    for (auto it = clients.begin(); it != clients.end();) {
      if (!FD_ISSET(*it, &readable)) {
        ++it;
        continue;
      }
      modbus_set_socket(context, *it);
      const int received = modbus_receive(context, query);
      if (received > 0) {
        modbus_reply(context, query, received, image);
        physics();  // a written coil acts at once
        ++it;
      } else if (received == -1) {
        close(*it);
        it = clients.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const int c : clients) close(c);
  close(listener);
  modbus_mapping_free(image);
  modbus_free(context);
  cellnet::sim::remove_world(options.world);
  return 0;
}
