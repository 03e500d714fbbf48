// SPDX-License-Identifier: Apache-2.0
// `cellnet run CELL.yaml [--until-idle] [--resume [--resume-intact]] [--set KEY=VALUE ...] [--split-by controller |
// --part CONTROLLER] [--transport shm|dds]`: the supervisor.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/plugin_host/own_library.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/journal_reader.hpp"
#include "cellnet/runtime/run.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "plugin_dirs.hpp"
#include "run_outcome.hpp"

namespace cellnet::cli {
namespace {

extern "C" void on_stop_signal(int) {
  runtime::stop_requests().stop.store(true);
}
extern "C" void on_estop_signal(int) {
  runtime::stop_requests().estop.store(true);
}

/// `--resume-or-fresh` of a cell split by controller (which never writes the cell's own `journal:` file): resume
/// when any part's journal holds records, the parts whose journals hold none fresh. A cell that cannot be split
/// starts fresh; the launcher then refuses it with every reason.
void resume_split_or_fresh(const runtime::CellConfig& config, runtime::RunOptions& options) {
  std::ostringstream ignored;
  const auto split = runtime::load_split(config, ignored);
  if (!split) return;
  auto fresh = runtime::parts_without_records(config, split->plan);
  options.resume = fresh.size() < split->plan.parts.size();
  if (options.resume) options.fresh_parts = std::move(fresh);
}

class RunCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand("run", "Run a cell: its net, its device plugins, its control socket");
    sub->add_option("CELL", config_, "cell configuration (configs/*.yaml)")->required();
    sub->add_flag("--until-idle", options_.until_idle,
                  "exit 0 once the net is quiescent and no device is busy (3 on an unhandled alarm)");
    sub->add_flag(
        "--resume", options_.resume,
        "go on after a crash from the cell's journal: its last marking, the stale segment, the device "
        "processes that outlived the supervisor");
    sub->add_flag(
           "--resume-intact", options_.resume_intact,
           "with --resume: when the journal is damaged, resume from its last intact record (the firings "
           "after it are lost; see README)")
        ->needs("--resume");
    sub->add_flag("--resume-or-fresh", resume_or_fresh_,
                  "resume (as --resume) when the cell's journal holds records (split by controller: any of its "
                  "parts' journals; a part whose journal holds none starts fresh), else start fresh: what a service "
                  "manager's restart wants after a crash or a power cut (cellnet@.service)")
        ->excludes("--resume");
    sub->add_option("--set", overrides_,
                    "override a config value: KEY=VALUE, KEY a dotted path (world.parts=5; a device's parameter: "
                    "devices.NAME.params.PARAM, PARAM whole with its dots)");
    sub->add_option(
           "--split-by", split_by_,
           "run one supervisor process per controller of the net (the `controller` tags of its places), "
           "their shared transitions carried out as gate messages; each is cell CELL.CONTROLLER for "
           "`cellnet status`")
        ->check(CLI::IsMember({"controller"}));
    sub->add_option("--part", options_.part,
                    "run only this controller's part of the cell split by controller (--split-by starts one per "
                    "controller; on several machines, start one on each, over --transport dds)");
    sub->add_option("--transport", transport_,
                    "what carries the gate messages of a split cell: shm (shared memory, one machine; the "
                    "default) or dds (Cyclone DDS; the cell file's split.dds names domain and configuration)")
        ->check(CLI::IsMember({"shm", "dds"}));
    sub->add_flag("--log-commands", options_.log_commands,
                  "log every command as it is sent: seq, device, command, place");
    sub->add_option("--log-level", log_level_,
                    "lowest level of the log lines shown: trace (each firing), debug (each command), info "
                    "(default), warn, error; the summary always shows. Default from CELLNET_LOG_LEVEL")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    return sub;
  }

  int run() override {
    if (log_level_.empty()) {
      if (const char* env = std::getenv("CELLNET_LOG_LEVEL"); env != nullptr && *env != '\0')
        log_level_ = env;
    }
    if (!log_level_.empty()) {
      const auto level = runtime::parse_log_level(log_level_);
      if (!level) {
        std::cerr << "CELLNET_LOG_LEVEL: '" << log_level_
                  << "' is not a log level (trace, debug, info, warn, error)\n";
        return USAGE;
      }
      options_.log_level = *level;
    }
    if (!transport_.empty() && split_by_.empty() && options_.part.empty()) {
      std::cerr << "cellnet run: --transport is for a split cell: add --split-by controller or --part CONTROLLER\n";
      return USAGE;
    }
    // The same as the cell file's `split.transport`, and passed on to every part with the other overrides.
    if (!transport_.empty()) overrides_.push_back("split.transport=" + transport_);
    auto loaded = runtime::load_cell_config(config_, overrides_);
    if (!loaded.ok()) {
      std::cerr << base::format_compiler_style(loaded.diagnostics);
      return REFUSED;
    }
    runtime::CellConfig config = std::move(*loaded.config);
    config.plugin_dirs = plugin_dirs(config.plugin_dirs);
    if (resume_or_fresh_) {
      if (!options_.part.empty())
        options_.resume = runtime::journal_holds_records(runtime::part_journal_path(config.journal, options_.part));
      else if (!split_by_.empty())
        resume_split_or_fresh(config, options_);
      else
        options_.resume = runtime::journal_holds_records(config.journal);
    }
    options_.device_program = plugin::this_program();
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    action.sa_handler = on_estop_signal;
    sigaction(SIGUSR1, &action, nullptr);
    // The log is what an operator tails (and what is left after a crash): each line goes out as it is
    // written, also when stdout is a file. std::cout writes through stdio, so stdio's line buffering applies.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    if (!split_by_.empty() && options_.part.empty()) {
      // Each controller's supervisor reads the same files with the same overrides.
      std::vector<std::string> part_args{"run", config_};
      for (const auto& o : overrides_) part_args.insert(part_args.end(), {"--set", o});
      if (options_.log_commands) part_args.emplace_back("--log-commands");
      // A part run until idle ends on an unhandled alarm; without it, it holds for the operator's ack.
      if (options_.until_idle) part_args.emplace_back("--until-idle");
      part_args.insert(part_args.end(), {"--log-level", runtime::to_string(options_.log_level)});
      return exit_code(
          runtime::run_split_cell(config, options_, part_args, outcome_of, std::cout, std::cerr));
    }
    return exit_code(runtime::run_cell(config, options_, std::cout, std::cerr));
  }

 private:
  std::string config_;
  std::vector<std::string> overrides_;
  bool resume_or_fresh_ = false;
  std::string split_by_;
  std::string transport_;
  std::string log_level_;
  runtime::RunOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_run_command() {
  return std::make_unique<RunCommand>();
}

}  // namespace cellnet::cli
