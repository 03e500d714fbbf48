// SPDX-License-Identifier: Apache-2.0
// `cellnet stop CELL [--timeout S]`: an orderly stop through the control socket (the `stop` verb, as SIGTERM
// would do it), then waits until the cell's process has ended.
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <thread>

#include "cell_client.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/names.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

constexpr auto POLL_PERIOD = std::chrono::milliseconds(50);

/// True while process pid exists and has not ended (a zombie waiting for its parent has ended).
bool process_lives(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  // pid (comm) state ...: comm may hold spaces, so the state is the first field after the last ')'.
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: kill's answer is all there is
  const auto close = line.rfind(')');
  if (close == std::string::npos || close + 2 >= line.size()) return true;
  const char state = line[close + 2];
  return state != 'Z' && state != 'X';
}

class StopCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "stop",
        "Stop a running cell in order through its control socket (as SIGTERM does: devices told to stop, journal "
        "closed) and wait until its process has ended; exit 5 if no such cell runs, 3 if it does not end in time");
    sub->add_option("CELL", cell_, "cell name (CELL.CONTROLLER for one controller of a split cell)")->required();
    sub->add_option("--timeout", timeout_s_, "seconds to wait for the cell's process to end")
        ->check(CLI::Range(0.0, 3600.0))
        ->capture_default_str();
    return sub;
  }

  int run() override {
    json result;
    if (int rc = ask_cell(cell_, "stop", json::object(), result); rc != OK) return rc;
    const auto started = std::chrono::steady_clock::now();
    const auto deadline = started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(timeout_s_));
    const pid_t pid = result.value("pid", 0);
    const std::string socket = ipc::control_socket_path(ipc::segment_name(cell_));
    // Gone when its process has ended; a cell that does not say its pid is gone when its socket no longer
    // answers.
    auto gone = [&] {
      if (pid > 0) return !process_lives(pid);
      auto answer = ipc::control_request(socket, {{"verb", "identify"}}, POLL_PERIOD * 4);
      return !answer.ok() && answer.error().code == ipc::ErrorCode::NO_SUCH_CELL;
    };
    while (!gone()) {
      if (std::chrono::steady_clock::now() >= deadline) {
        std::cerr << "cellnet stop: cell '" << cell_ << "'" << (pid > 0 ? " (process " + std::to_string(pid) + ")" : "")
                  << " was asked to stop but has not ended within " << timeout_s_ << " s"
                  << (pid > 0 ? "; `kill -KILL " + std::to_string(pid) + "` ends it at once" : "") << "\n";
        return RUNTIME_FAULT;
      }
      std::this_thread::sleep_for(POLL_PERIOD);
    }
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::cout << "cell '" << cell_ << "' stopped";
    if (pid > 0) std::cout << " (process " << pid << ")";
    std::cout << " in " << std::fixed << std::setprecision(2) << took << " s\n";
    return OK;
  }

 private:
  std::string cell_;
  double timeout_s_ = 30.0;
};

}  // namespace

std::unique_ptr<Command> make_stop_command() { return std::make_unique<StopCommand>(); }

}  // namespace cellnet::cli
