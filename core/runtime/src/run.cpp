// SPDX-License-Identifier: Apache-2.0
// `cellnet run`'s entry: a whole cell, one controller's part of a split cell, or the split cell's launcher.
#include "cellnet/runtime/run.hpp"

#include "split/part.hpp"
#include "split/split_launcher.hpp"
#include "supervisor/supervisor.hpp"

namespace cellnet::runtime {

Outcome run_cell(const CellConfig& config, const RunOptions& options, std::ostream& log, std::ostream& err) {
  if (!options.part.empty()) return detail::run_part(config, options, log, err);
  detail::Supervisor supervisor(config, options, log, err);
  return supervisor.run();
}

Outcome run_split_cell(const CellConfig& config, const RunOptions& options,
                       const std::vector<std::string>& part_args, const ExitStatusReader& read_exit,
                       std::ostream& log, std::ostream& err) {
  return detail::launch_split_cell(config, options, part_args, read_exit, log, err);
}

}  // namespace cellnet::runtime
