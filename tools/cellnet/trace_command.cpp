// SPDX-License-Identifier: Apache-2.0
// `cellnet trace`: follow a running cell's events; `--continue` lets a held engine go on.
#include <iostream>

#include "cell_client.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "tracer.hpp"

namespace cellnet::cli {
namespace {

class TraceCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "trace", "Follow a running cell's firings, markings, commands, statuses, signals, samples, forces, reloads and alarms (exit 5 if none runs)");
    sub->add_option("CELL", options_.cell, "cell name")->required();
    sub->add_flag("--json", options_.json, "one JSON object per event (a `type` field), instead of readable lines");
    sub->add_option("--record", options_.record, "also write every event to FILE, a record `cellnet replay` reads");
    sub->add_option("--chrome", options_.chrome,
                    "also write Chrome trace-event JSON to FILE (Perfetto UI, chrome://tracing): a track per device");
    sub->add_option("--device", options_.device, "show only this device's commands, statuses, samples, alarms and attachments");
    sub->add_option("--place", options_.place, "show only events of this place (firings that change it, its commands)");
    sub->add_option("--break", options_.breaks,
                    "hold the engine before TRANSITION fires, until Enter (or --continue); repeatable; needs allow_breakpoints")
        ->allow_extra_args(false);
    sub->add_flag("--continue", continue_, "let the held engine of CELL go on, then exit");
    return sub;
  }

  int run() override {
    if (!continue_) return run_tracer(options_, std::cout, std::cerr);
    nlohmann::json result;
    if (int rc = ask_cell(options_.cell, "continue", nlohmann::json::object(), result); rc != OK) return rc;
    std::cout << options_.cell << ": continued at " << result.value("continued", "") << "\n";
    return OK;
  }

 private:
  TraceOptions options_;
  bool continue_ = false;
};

}  // namespace

std::unique_ptr<Command> make_trace_command() { return std::make_unique<TraceCommand>(); }

}  // namespace cellnet::cli
