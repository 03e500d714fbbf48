// SPDX-License-Identifier: Apache-2.0
// YAML export reads back to the same net; DOT and the table show what the engine runs.
#include <gtest/gtest.h>

#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/net/io/pnml_writer.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/net/io/table_writer.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "net_text.hpp"
#include "test_paths.hpp"

namespace cellnet::net {
namespace {

const char* const RICH = R"(
net: rich
arbitration: {policy: round-robin, seed: 4}
places:
  - {id: ready, tokens: 1, label: "Ready to go", position: [10.5, 20]}
  - {id: robot, tokens: 2, capacity: 2, controller: arm}
  - id: grasp
    action: {device: hand, command: GRASP, program: progs/g.prg, params: {force: "12"}, timeout: 1.5, alarm: alarm.grasp}
    on_alarm: stop_cell
  - {id: m, tokens: 1, mutex: true}
  - done
transitions:
  - {id: start, in: [ready, robot], out: [grasp], read: [m], permissive: [go, "place:m"], inhibitive: [estop], priority: 2, controller: arm}
  - {id: end, in: [grasp], out: [done, robot]}
  - {id: failed, in: [grasp], out: [ready, robot], permissive: ["timeout:grasp"]}
)";

TEST(NetExport, YamlExportReadsBackToTheSameNet) {
  const auto dir = test::scratch_dir();
  auto original = load_net(test::write_file(dir, "rich.yaml", RICH));
  ASSERT_TRUE(original.ok()) << original.diagnostics.to_string();
  const std::string out_file = (dir / "out" / "again.yaml").string();
  std::filesystem::create_directories(dir / "out");
  const std::string text = to_yaml(*original.net, out_file);
  test::write_file(dir / "out", "again.yaml", text);
  auto again = load_net(out_file);
  ASSERT_TRUE(again.ok()) << again.diagnostics.to_string() << text;
  EXPECT_EQ(to_yaml(*again.net, out_file), text);
  const Place* grasp = again.net->find_place("grasp");
  ASSERT_NE(grasp, nullptr);
  EXPECT_EQ(std::filesystem::path(grasp->action->program).lexically_normal(),
            std::filesystem::path(original.net->find_place("grasp")->action->program).lexically_normal());
  EXPECT_EQ(grasp->action->params.at("force"), "12");
  EXPECT_EQ(*grasp->action->timeout_s, 1.5);
  EXPECT_EQ(grasp->action->on_alarm, OnAlarm::STOP_CELL);
  // PNML carries it too.
  const auto pnml = parse_pnml(to_pnml(*original.net), "rich.pnml");
  ASSERT_TRUE(pnml.ok()) << pnml.diagnostics.to_string();
  EXPECT_EQ(pnml.net->find_place("grasp")->action->on_alarm, OnAlarm::STOP_CELL);
  EXPECT_EQ(again.net->find_place("ready")->position->x, 10.5);
  EXPECT_EQ(again.net->policy, Policy::ROUND_ROBIN);
  EXPECT_EQ(again.net->seed, 4U);
  EXPECT_EQ(again.net->find_transition("start")->priority, 2);
  EXPECT_EQ(again.net->find_transition("start")->reads.size(), 1U);
}

TEST(NetExport, DotFillsMarkedPlacesAndDrawsGatesDashed) {
  const std::string dot = to_dot(*test::compile_text(RICH));
  EXPECT_EQ(dot.rfind("digraph \"rich\" {", 0), 0U);
  EXPECT_NE(dot.find("\"p:ready\" [shape=circle, label=\"ready\\nReady to go\", style=filled"), std::string::npos) << dot;
  EXPECT_EQ(dot.find("\"p:done\" [shape=circle, label=\"done\", style=filled"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"s:go\" -> \"t:start\" [style=dashed"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"s:estop\" -> \"t:start\" [style=dashed, color=\"#08519c\", arrowhead=odot"), std::string::npos);
  EXPECT_NE(dot.find("\"p:m\" -> \"t:start\" [dir=both"), std::string::npos) << dot;
}

TEST(NetExport, TableShowsMasksGatesAndTheImplicitEndStatus) {
  const std::string table = to_table(*test::compile_text(RICH));
  EXPECT_NE(table.find("5 places, 3 transitions"), std::string::npos) << table;
  EXPECT_NE(table.find("in   11000  0 1"), std::string::npos) << table;
  EXPECT_NE(table.find("read 00010  3"), std::string::npos) << table;
  EXPECT_NE(table.find("(implicit)"), std::string::npos) << table;
  EXPECT_NE(table.find("timeout=1.5s alarm=alarm.grasp"), std::string::npos) << table;
}

}  // namespace
}  // namespace cellnet::net
