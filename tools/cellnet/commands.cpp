// SPDX-License-Identifier: Apache-2.0
#include "commands.hpp"

namespace cellnet::cli {

std::vector<std::unique_ptr<Command>> all_commands() {
  std::vector<std::unique_ptr<Command>> out;
  out.push_back(make_check_command());
  out.push_back(make_export_command());
  out.push_back(make_sim_command());
  out.push_back(make_run_command());
  out.push_back(make_status_command());
  out.push_back(make_list_command());
  out.push_back(make_stop_command());
  out.push_back(make_signal_command());
  out.push_back(make_ack_command());
  out.push_back(make_why_command());
  out.push_back(make_choose_command());
  out.push_back(make_teach_command());
  out.push_back(make_reload_command());
  out.push_back(make_trace_command());
  out.push_back(make_web_command());
  out.push_back(make_replay_command());
  out.push_back(make_stats_command());
  out.push_back(make_device_command());
  out.push_back(make_analyze_command());
  out.push_back(make_import_command());
  out.push_back(make_workflow_command());
  out.push_back(make_vision_command());
  out.push_back(make_translate_command());
  return out;
}

}  // namespace cellnet::cli
