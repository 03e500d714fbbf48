// SPDX-License-Identifier: Apache-2.0
// `cellnet status`, `cellnet signal` (with forcing), `cellnet ack`: requests to a running cell through its
// control socket.
#include <cstdio>
#include <iostream>

#include "cell_client.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

class StatusCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "status",
        "Marking, devices, alarms, pending choices, forces and net identity of a running cell (exit 5 if none "
        "runs)");
    sub->add_option("CELL", cell_, "cell name")->required();
    sub->add_flag("--json", json_, "the status as one JSON object");
    return sub;
  }
  int run() override {
    json status;
    if (int rc = ask_cell(cell_, "status", json::object(), status); rc != OK) return rc;
    if (json_) {
      std::cout << status.dump() << "\n";
      return OK;
    }
    const auto& net = status["net"];
    std::printf("cell %s  net %s  up %.1f s  %llu firings\n", status["cell"].get<std::string>().c_str(),
                net["name"].get<std::string>().c_str(), status["uptime_s"].get<double>(),
                static_cast<unsigned long long>(status["firings"].get<std::uint64_t>()));
    std::printf("net file %s  hash %s  reload generation %llu\n", net["file"].get<std::string>().c_str(),
                net["hash"].get<std::string>().c_str(),
                static_cast<unsigned long long>(net["generation"].get<std::uint64_t>()));
    std::string marked;
    for (const auto& [place, tokens] : status["marking"].items()) {
      if (tokens.get<std::uint64_t>() == 0) continue;
      marked += " " + place + (tokens.get<std::uint64_t>() > 1 ? "*" + tokens.dump() : "");
    }
    std::printf("marked:%s\n", marked.empty() ? " (none)" : marked.c_str());
    for (const auto& d : status["devices"]) {
      const std::string command = d["command"].is_null() ? "idle"
                                                         : d["command"]["command"].get<std::string>() + " (place " +
                                                               d["command"]["place"].get<std::string>() + ")";
      std::printf("device %-12s %-9s %s\n", d["name"].get<std::string>().c_str(),
                  d["state"].get<std::string>().c_str(), command.c_str());
    }
    std::string alarms;
    for (const auto& a : status["alarms"]) {
      const std::string message = a.value("message", "");
      alarms += " " + a["name"].get<std::string>() + (message.empty() ? "" : " (" + message + ")") +
                (a.value("handled", true) ? "" : " [unhandled]");
    }
    std::printf("alarms:%s\n", alarms.empty() ? " none" : alarms.c_str());
    if (const auto& held = status.value("held_by_alarms", json::array()); !held.empty()) {
      std::string names;
      for (const auto& a : held) names += (names.empty() ? "" : ", ") + a.get<std::string>();
      std::printf("held: nothing fires until `cellnet ack` of %s\n", names.c_str());
    }
    for (const auto& c : status.value("choices", json::array())) {
      std::string candidates;
      for (const auto& t : c["candidates"]) candidates += " " + t.get<std::string>();
      std::printf("choice at %s, waiting for `cellnet choose %s TRANSITION`:%s\n",
                  c["conflict"].get<std::string>().c_str(), cell_.c_str(), candidates.c_str());
    }
    std::string forces;
    for (const auto& f : status["forces"]) {
      forces += " " + f["signal"].get<std::string>() + "=" + (f["value"].get<bool>() ? "1" : "0") + " (underneath " +
                (f["held"].get<bool>() ? "1" : "0") + ")";
    }
    std::printf("forces:%s\n", forces.empty() ? " none" : forces.c_str());
    return OK;
  }

 private:
  std::string cell_;
  bool json_ = false;
};

class SignalCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "signal",
        "Set an operator signal of a running cell: NAME=VALUE (estop=1 stops every device); --force holds any gate "
        "at VALUE until `NAME --release`");
    sub->add_option("CELL", cell_, "cell name")->required();
    sub->add_option("ASSIGNMENT", assignment_, "NAME=VALUE, VALUE 1/0/true/false (just NAME with --release)")
        ->required();
    auto* force = sub->add_flag("--force", force_,
                                "force the gate to VALUE: writes by devices and operators are held back until release");
    sub->add_flag("--release", release_, "end the force of NAME; it takes the last value written meanwhile")
        ->excludes(force);
    sub->add_flag("--json", json_, "the cell's answer as one JSON object ({\"error\": {code, message}} when refused)");
    return sub;
  }
  int run() override {
    if (release_) return release();
    const auto eq = assignment_.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "cellnet signal: expected NAME=VALUE, e.g. start=1 (or NAME --release)\n";
      return USAGE;
    }
    const std::string name = assignment_.substr(0, eq);
    const std::string text = assignment_.substr(eq + 1);
    bool value = false;
    if (text == "1" || text == "true" || text == "on") {
      value = true;
    } else if (text != "0" && text != "false" && text != "off") {
      std::cerr << "cellnet signal: value '" << text << "' must be 1, 0, true or false\n";
      return USAGE;
    }
    json result;
    const int rc = ask_cell(cell_, force_ ? "force" : "signal", {{"name", name}, {"value", value}}, result);
    if (json_) return print_json_answer(rc, cell_, result);
    if (rc != OK) return rc;
    if (force_) {
      std::cout << cell_ << ": " << name << " forced to " << (value ? 1 : 0) << " (until `cellnet signal " << cell_
                << " " << name << " --release`)\n";
    } else if (result.value("held", false)) {
      std::cout << cell_ << ": " << name << " = " << (value ? 1 : 0)
                << " held back: the signal is forced; it applies on release\n";
    } else {
      std::cout << cell_ << ": " << name << " = " << (value ? 1 : 0) << "\n";
    }
    return OK;
  }

 private:
  int release() {
    if (assignment_.find('=') != std::string::npos) {
      std::cerr << "cellnet signal: --release takes just the NAME, not NAME=VALUE\n";
      return USAGE;
    }
    json result;
    const int rc = ask_cell(cell_, "release", {{"name", assignment_}}, result);
    if (json_) return print_json_answer(rc, cell_, result);
    if (rc != OK) return rc;
    std::cout << cell_ << ": " << assignment_ << " released, now " << (result.value("value", false) ? 1 : 0) << "\n";
    return OK;
  }

  std::string cell_;
  std::string assignment_;
  bool force_ = false;
  bool release_ = false;
  bool json_ = false;
};

class AckCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("ack",
                                   "Acknowledge and clear an alarm of a running cell (a cell held by unhandled "
                                   "alarms fires again once every one is acknowledged)");
    sub->add_option("CELL", cell_, "cell name")->required();
    sub->add_option("ALARM", alarm_, "alarm signal, e.g. timeout:move")->required();
    sub->add_flag("--json", json_, "the cell's answer as one JSON object ({\"error\": {code, message}} when refused)");
    return sub;
  }
  int run() override {
    json result;
    const int rc = ask_cell(cell_, "ack", {{"alarm", alarm_}}, result);
    if (json_) return print_json_answer(rc, cell_, result);
    if (rc != OK) return rc;
    std::cout << cell_ << ": " << alarm_ << " acknowledged\n";
    return OK;
  }

 private:
  std::string cell_;
  std::string alarm_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_status_command() { return std::make_unique<StatusCommand>(); }
std::unique_ptr<Command> make_signal_command() { return std::make_unique<SignalCommand>(); }
std::unique_ptr<Command> make_ack_command() { return std::make_unique<AckCommand>(); }

}  // namespace cellnet::cli
