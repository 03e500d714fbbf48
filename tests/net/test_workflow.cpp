// SPDX-License-Identifier: Apache-2.0
// Work-flow graphs (issue 13 item 6, paper Fig. 13): the file read with FILE:LINE:COL errors, and the conceptual
// net it becomes, compared with Fig. 14 (nets/carrying.yaml).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/net/workflow.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

const char* const TWO_MACHINES = R"(workflow: w
machines:
  - {id: arm}
  - {id: mobile, device: agv}
resources: [{id: zone}]
steps:
  - {id: pick, machine: arm}
  - {id: load, machine: arm, with: [mobile], resources: [zone]}
  - {id: carry, machine: mobile, command: MOVE_TO}
flows:
  - {from: pick, to: load}
  - {id: loaded, from: load, to: carry}
)";

/// The first problem reading `text` reports, as FILE:LINE:COL: message.
std::string first_problem(const std::string& text) {
  const auto result = net::parse_workflow(text, "w.flow.yaml");
  EXPECT_FALSE(result.diagnostics.ok());
  return result.diagnostics.ok() ? std::string{} : base::format(result.diagnostics.items().front());
}

net::Net net_of(const std::string& text) {
  const auto result = net::parse_workflow(text, "w.flow.yaml");
  EXPECT_TRUE(result.diagnostics.ok()) << result.diagnostics.to_string();
  return result.workflow ? net::conceptual_net(*result.workflow) : net::Net{};
}

std::vector<std::string> place_ids(const std::vector<net::Arc>& arcs) {
  std::vector<std::string> out;
  for (const auto& a : arcs) out.push_back(a.place);
  return out;
}

TEST(Workflow, StepsBecomeActionPlacesOfTheirMachinesDevices) {
  const auto sut = net_of(TWO_MACHINES);
  const auto* load = sut.find_place("load");
  ASSERT_NE(load, nullptr);
  ASSERT_TRUE(load->action.has_value());
  EXPECT_EQ(load->action->device, "arm");
  EXPECT_EQ(load->action->command, "LOAD");
  EXPECT_EQ(load->controller, "arm");
  EXPECT_EQ(sut.find_place("carry")->action->device, "agv");
  EXPECT_EQ(sut.find_place("carry")->action->command, "MOVE_TO");
  EXPECT_EQ(sut.find_place("arm_idle")->tokens, 1U);
  EXPECT_EQ(sut.find_place("mobile_in_load")->controller, "mobile");
  EXPECT_TRUE(sut.find_place("zone")->mutex);
}

TEST(Workflow, AFlowTakesTheMachinesTheNextStepNeedsAndGivesBackTheRest) {
  const auto sut = net_of(TWO_MACHINES);
  const auto* to_load = sut.find_transition("pick_to_load");
  ASSERT_NE(to_load, nullptr);
  EXPECT_EQ(place_ids(to_load->inputs), (std::vector<std::string>{"pick", "mobile_idle", "zone"}));
  EXPECT_EQ(place_ids(to_load->outputs), (std::vector<std::string>{"load", "mobile_in_load"}));
  const auto* loaded = sut.find_transition("loaded");
  ASSERT_NE(loaded, nullptr);
  EXPECT_EQ(place_ids(loaded->inputs), (std::vector<std::string>{"load", "mobile_in_load"}));
  EXPECT_EQ(place_ids(loaded->outputs), (std::vector<std::string>{"carry", "arm_idle", "zone"}));
  EXPECT_EQ(place_ids(sut.find_transition("start_pick")->inputs), std::vector<std::string>{"arm_idle"});
  EXPECT_EQ(place_ids(sut.find_transition("end_carry")->outputs), std::vector<std::string>{"mobile_idle"});
}

TEST(Workflow, BadInputIsRefusedAtItsLineAndColumn) {
  EXPECT_EQ(first_problem("machines: [{id: arm}]\nsteps:\n  - {id: pick, machine: arn}\n"),
            "w.flow.yaml:3:5: step 'pick': no machine 'arn' (did you mean 'arm'?)");
  EXPECT_EQ(first_problem("machines: [{id: arm}]\nsteps: [{id: pick, machine: arm}]\nflows:\n  - {from: pik}\n"),
            "w.flow.yaml:4:5: flow: `from` names no step 'pik' (did you mean 'pick'?)");
  EXPECT_EQ(first_problem("machines: [{id: arm, devise: x}]\nsteps: [{id: pick, machine: arm}]\n"),
            "w.flow.yaml:1:22: unknown key 'devise' in machine (did you mean 'device'?)");
  EXPECT_EQ(first_problem("machines: [{id: arm}]\nsteps: [{id: p, machine: arm}, {id: p, machine: arm}]\n"),
            "w.flow.yaml:2:32: duplicate step 'p'");
  EXPECT_EQ(first_problem("machines: [{id: arm}]\nsteps: [{id: p, machine: arm}]\nflows: [{from: p, to: p}]\n"),
            "w.flow.yaml:3:9: a flow from step 'p' to itself");
  EXPECT_NE(first_problem("steps: [{id: p, machine: arm}").find("w.flow.yaml:1:"), std::string::npos);
  EXPECT_NE(first_problem("machines: [{id: arm}]\n").find("at least one step"), std::string::npos);
}

TEST(Workflow, AnIdTheNetAlreadyHasIsRefusedWhereTheStepIsWritten) {
  const auto result = net::workflow_net(source_path("tests/net/data/clash.flow.yaml"));
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.diagnostics.to_string().find("clash.flow.yaml:5:5: duplicate place id 'arm_idle'"),
            std::string::npos)
      << result.diagnostics.to_string();
}

/// The carrying task's work flow and Fig. 14 (nets/carrying.yaml): every step is an action place of Fig. 14
/// with the same device and command; every flow with an id Fig. 14 has consumes the same steps and produces
/// some of the steps it produces there (Fig. 14 adds the signal places and the mobile robot's own moves); and
/// the shared transitions of the conceptual net, where two machines meet, are shared between the same two
/// controllers in Fig. 14.
TEST(Workflow, TheCarryingWorkFlowHasTheStructureOfFig14) {
  const auto generated = net::workflow_net(source_path("nets/workflows/carrying.flow.yaml"));
  ASSERT_TRUE(generated.ok()) << generated.diagnostics.to_string();
  const auto fig14 = net::load_net(source_path("nets/carrying.yaml"));
  ASSERT_TRUE(fig14.ok()) << fig14.diagnostics.to_string();
  const net::Net& sut = *generated.net;
  std::set<std::string> steps;
  for (const auto& p : sut.places) {
    if (!p.action) continue;
    steps.insert(p.id);
    const auto* theirs = fig14.net->find_place(p.id);
    ASSERT_NE(theirs, nullptr) << p.id;
    ASSERT_TRUE(theirs->action.has_value()) << p.id;
    EXPECT_EQ(theirs->action->device, p.action->device) << p.id;
    EXPECT_EQ(theirs->action->command, p.action->command) << p.id;
  }
  EXPECT_EQ(steps.size(), 5U);
  auto step_places = [&](const std::vector<net::Arc>& arcs) {
    std::set<std::string> out;
    for (const auto& a : arcs) {
      if (steps.count(a.place) != 0) out.insert(a.place);
    }
    return out;
  };
  auto controllers = [](const net::Net& net, const net::Transition& t) {
    std::set<std::string> out;
    for (const auto* arcs : {&t.inputs, &t.outputs}) {
      for (const auto& a : *arcs) {
        const auto* p = net.find_place(a.place);
        if (p != nullptr && !p->controller.empty()) out.insert(p->controller);
      }
    }
    return out;
  };
  std::size_t compared = 0;
  std::size_t shared = 0;
  for (const auto& t : sut.transitions) {
    const auto* theirs = fig14.net->find_transition(t.id);
    if (theirs == nullptr) continue;
    ++compared;
    EXPECT_EQ(step_places(t.inputs), step_places(theirs->inputs)) << t.id;
    const auto produced = step_places(t.outputs);
    const auto their_produced = step_places(theirs->outputs);
    EXPECT_TRUE(std::includes(their_produced.begin(), their_produced.end(), produced.begin(), produced.end()))
        << t.id;
    if (controllers(sut, t).size() < 2) continue;
    ++shared;
    EXPECT_EQ(controllers(sut, t), controllers(*fig14.net, *theirs)) << t.id;
  }
  EXPECT_EQ(compared, 7U);
  EXPECT_EQ(shared, 2U) << "start_loading and end_loading";
}

}  // namespace
}  // namespace cellnet::test
