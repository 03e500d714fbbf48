// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Work-flow graphs (paper section 4.1, Fig. 13): the steps a part goes through, the machine in charge of
/// each, the flows between them and the shared resources, and the conceptual net they become ("the work flow
/// diagram is transformed into a conceptual net model considering machines in charge of each processing").
/// The file format is in nets/README.md "Work-flow graphs".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/load_result.hpp"

namespace cellnet::net {

/// A machine of the cell: its idle place holds one token while it is in charge of no step.
struct WorkflowMachine {
  std::string id;
  std::string device;  ///< the device its steps are sent to unless a step names another
  std::string label;
  base::SourceLocation where;
};

/// A shared resource (a buffer, a shared workspace): a mutex place a step holds from its start to its end.
struct WorkflowResource {
  std::string id;
  std::string label;
  base::SourceLocation where;
};

/// A processing step: one action place bound to the device of the machine in charge; the machines `with` it
/// attend the step (the mobile robot holding still while the arm loads it) and are busy until it ends.
struct WorkflowStep {
  std::string id;
  std::string label;
  std::string machine;
  std::vector<std::string> with;
  std::string device;   ///< "" for the machine's device
  std::string command;  ///< "" for the step's id in capitals
  std::vector<std::string> resources;
  base::SourceLocation where;
};

/// A flow of the part from one step to the next; without `from` it enters the work flow (a part arrives), without
/// `to` it leaves it. Its gates go to the transition it becomes.
struct WorkflowFlow {
  std::string id;  ///< "" for a name made from its ends
  std::string label;
  std::string from;
  std::string to;
  std::vector<std::string> permissive;
  std::vector<std::string> inhibitive;
  base::SourceLocation where;
};

/// A whole work-flow file.
struct Workflow {
  std::string name;
  std::string file;
  std::vector<WorkflowMachine> machines;
  std::vector<WorkflowResource> resources;
  std::vector<WorkflowStep> steps;
  std::vector<WorkflowFlow> flows;
  base::SourceLocation where;
};

/// A work flow, when one could be read, and every problem with FILE:LINE:COL.
struct WorkflowResult {
  std::optional<Workflow> workflow;
  base::Diagnostics diagnostics;
};

/// Parses a work-flow file's text (`file` names it in messages) and checks its references: machines, steps and
/// resources named exist (with a did-you-mean), ids are unique, every step is reached.
WorkflowResult parse_workflow(std::string_view text, const std::string& file);
/// parse_workflow of a file's contents.
WorkflowResult read_workflow_file(const std::string& path);

/// The conceptual net of a checked work flow: per machine an idle place, per resource a mutex place, per step an
/// action place (and a place per attending machine), per flow a transition that hands the part on, taking the
/// machines the next step needs and giving back those it no longer does (a shared transition where two machines
/// meet); a step no flow enters starts from its machines' idle places (`start_STEP`), one no flow leaves gives
/// them back (`end_STEP`). Each element carries the location of what it was made from.
Net conceptual_net(const Workflow& workflow);

/// read_workflow_file, then conceptual_net, validated as a net: what `cellnet workflow` writes.
LoadResult workflow_net(const std::string& path);

}  // namespace cellnet::net
