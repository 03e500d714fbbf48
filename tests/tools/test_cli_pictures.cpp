// SPDX-License-Identifier: Apache-2.0
// Pictures a user would rather look at than read (issue 17, item 5): `analyze --witness-dot` draws a
// deadlock's witness and dead marking, `export --to svg` draws the net through Graphviz's library.
#include <gtest/gtest.h>

#include "run_command.hpp"
#include "test_paths.hpp"
#include "two_robot_deadlock.hpp"

namespace cellnet::test {
namespace {

TEST(CliPictures, WitnessDotDrawsTheDeadlocksWitnessAndDeadMarking) {
  const auto dir = scratch_dir();
  write_file(dir, "fig9.yaml", TWO_ROBOT_DEADLOCK);
  const auto r = run_cellnet("analyze fig9.yaml --quiet --witness-dot witness.dot", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string dot = read_all(dir / "witness.dot");
  ASSERT_EQ(dot.rfind("digraph \"fig9\" {", 0), 0U) << dot;
  EXPECT_NE(dot.find("label=\"r1_takeA\\n#1\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("label=\"r2_takeB\\n#2\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"p:r1_hasA\" [shape=circle, label=\"r1_hasA\", style=filled, fillcolor=\"#fb6a4a\""),
            std::string::npos)
      << dot;
  EXPECT_NE(dot.find("label=\"dead marking after 2 firings: r1_takeA, r2_takeB\""), std::string::npos) << dot;
  // --only without deadlock still finds the witness it is asked to draw.
  EXPECT_EQ(run_cellnet("analyze fig9.yaml --quiet --only safe --witness-dot only.dot", dir).exit_code, 0);
  EXPECT_NE(read_all(dir / "only.dot").find("#fb6a4a"), std::string::npos);
}

TEST(CliPictures, WitnessDotOfADeadlockFreeNetSaysSoAndHighlightsNothing) {
  const auto dir = scratch_dir();
  write_file(dir, "cycle.yaml",
             "net: cycle\nplaces: [{id: a, tokens: 1}, b]\ntransitions:\n  - {id: go, in: [a], out: [b]}\n"
             "  - {id: back, in: [b], out: [a]}\n");
  ASSERT_EQ(run_cellnet("analyze cycle.yaml --quiet --witness-dot w.dot", dir).exit_code, 0);
  const std::string dot = read_all(dir / "w.dot");
  EXPECT_NE(dot.find("label=\"no deadlock: nothing to highlight\""), std::string::npos) << dot;
  EXPECT_EQ(dot.find("#fb6a4a"), std::string::npos) << dot;
  EXPECT_EQ(dot.find("#fd8d3c"), std::string::npos) << dot;
  const auto unwritable = run_cellnet("analyze cycle.yaml --quiet --witness-dot no/such/dir/w.dot", dir);
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_NE(unwritable.err.find("no/such/dir/w.dot: error: cannot write"), std::string::npos) << unwritable.err;
}

TEST(CliPictures, ExportToSvgDrawsTheNetOrNamesDotWhenGraphvizIsMissing) {
  const auto dir = scratch_dir();
  write_file(dir, "fig9.yaml", TWO_ROBOT_DEADLOCK);
  const auto r = run_cellnet("export fig9.yaml --to svg -o fig9.svg", dir);
  if (r.err.find("built without Graphviz's library") != std::string::npos) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("use --to dot"), std::string::npos) << r.err;
    GTEST_SKIP() << "this build has no Graphviz library: checked only that the message names --to dot";
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = read_all(dir / "fig9.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos) << svg.substr(0, 400);
  EXPECT_NE(svg.find("<title>p:r1_idle</title>"), std::string::npos);
  EXPECT_NE(svg.find("<title>t:r2_release</title>"), std::string::npos);
  EXPECT_NE(svg.find("<title>p:A&#45;&gt;t:r1_takeA</title>"), std::string::npos) << "arcs are drawn too";
}

}  // namespace
}  // namespace cellnet::test
