// SPDX-License-Identifier: Apache-2.0
#pragma once
// A part of a split cell started on its own (`--part C --transport dds`, no launcher, maybe on another
// machine) does over DDS (ipc::ControlRelay) what the launcher does for the parts it starts: the part
// asked to reload (`cellnet reload CELL.C NET`) walks every part through the launcher's phases (SplitReload),
// sending the net's text, which each stores beside its journal so that its `--resume` finds the net it
// swapped to; and a part's unhandled alarm has every other part stop its devices.

#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "cellnet/ipc/control_relay.hpp"
#include "cellnet/ipc/dds_settings.hpp"
#include "cellnet/ipc/result.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/split_plan.hpp"
#include "split/split_reload.hpp"

namespace cellnet::runtime::detail {

/// Where a part stores the text of a net another part's reload sent it: beside its journal
/// (`JOURNAL.HASH.NAME`, NAME the sender's file name, HASH of the text, so a later refused reload of a file
/// of that name cannot overwrite the net a journal names), or in the temporary directory when the part keeps
/// no journal.
std::string reloaded_net_path(const std::string& journal, const std::string& part_cell,
                              const std::string& sent_path, const std::string& text);

/// One part's end of the DDS control requests of a split cell started part by part.
class LonePart {
 public:
  /// Answers one control request as this part's own control server would ({"verb", "args"} -> answer object).
  using AskSelf = std::function<nlohmann::json(const nlohmann::json& request)>;

  /// For controller `me` of `split`, the cell `whole` (the whole cell's configuration: its name and devices),
  /// journaling to `journal` (this part's journal, maybe empty).
  LonePart(const CellConfig& whole, const LoadedSplit& split, std::size_t me, std::string journal,
           std::ostream& log);

  /// Joins the DDS domain `settings` names (the cell file's `split.dds`) with the relay the others' reloads reach
  /// this part through.
  ipc::Result<bool> open(const ipc::DdsSettings& settings);
  /// `cellnet reload CELL.ME NET` on this part: the phases of every part, this one through `self`, the others
  /// over DDS; answers as the launcher's reload of a split cell does (reload_split_cell).
  /// @note This part's control server thread; blocks while the parts answer (bounded).
  nlohmann::json coordinate(const nlohmann::json& args, const AskSelf& self);
  /// This part raised unhandled alarm `alarm`: every other part is told to stop its devices and hold until it
  /// is acknowledged there (paper Fig. 19), as the launcher's pass_on_stops does; a part not reachable is
  /// logged.
  /// @note The engine thread; does not wait for the answers.
  void pass_on_stop(const std::string& alarm);

 private:
  /// A request another part sent: a stop passed on, or a phase of its reload. A prepare's net text is stored
  /// (reloaded_net_path) and named instead of the sender's path, then the request goes to this part's control
  /// socket; a commit taken updates the split this part knows it runs.
  /// @note The relay's thread.
  nlohmann::json serve(nlohmann::json request);
  /// The split after the reload prepared with `args` (its net loaded again).
  void take_prepared(const nlohmann::json& args);

  CellConfig whole_;
  std::vector<std::string> controllers_;  ///< in plan order; a reload keeps them
  std::size_t me_;
  std::string journal_;
  std::ostream& log_;
  std::mutex mutex_;  ///< running_ and prepared_: used by the control server's thread and the relay's
  RunningSplit running_;
  nlohmann::json prepared_;  ///< the args of the prepare this part last took from another part
  std::unique_ptr<ipc::ControlRelay> relay_;
};

}  // namespace cellnet::runtime::detail
