// SPDX-License-Identifier: Apache-2.0
#pragma once
// The subcommands. Each lives in its own file and registers its own options.

#include <CLI/CLI.hpp>
#include <memory>
#include <vector>

namespace cellnet::cli {

/// One subcommand of `cellnet`.
class Command {
 public:
  virtual ~Command() = default;
  /// Registers the subcommand and its options on `app`; returns the subcommand.
  virtual CLI::App* add(CLI::App& app) = 0;
  /// Runs after a successful parse; returns an ExitCode.
  virtual int run() = 0;
};

std::unique_ptr<Command> make_check_command();
std::unique_ptr<Command> make_analyze_command();
std::unique_ptr<Command> make_import_command();
std::unique_ptr<Command> make_export_command();
std::unique_ptr<Command> make_sim_command();
std::unique_ptr<Command> make_run_command();
std::unique_ptr<Command> make_status_command();
std::unique_ptr<Command> make_signal_command();
std::unique_ptr<Command> make_ack_command();
std::unique_ptr<Command> make_device_command();
std::unique_ptr<Command> make_vision_command();
std::unique_ptr<Command> make_translate_command();
std::unique_ptr<Command> make_why_command();
std::unique_ptr<Command> make_choose_command();
std::unique_ptr<Command> make_reload_command();
std::unique_ptr<Command> make_trace_command();
std::unique_ptr<Command> make_replay_command();
std::unique_ptr<Command> make_stats_command();
std::unique_ptr<Command> make_list_command();
std::unique_ptr<Command> make_stop_command();
std::unique_ptr<Command> make_workflow_command();
std::unique_ptr<Command> make_web_command();
std::unique_ptr<Command> make_teach_command();

/// Every subcommand of this build, in the order `--help` lists them.
std::vector<std::unique_ptr<Command>> all_commands();

}  // namespace cellnet::cli
