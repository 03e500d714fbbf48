// SPDX-License-Identifier: Apache-2.0
// A drawing of the net with a firing sequence and the marking it reaches pointed out: what `analyze
// --witness-dot` writes for a deadlock (issue 17, item 5).
#include <gtest/gtest.h>

#include "cellnet/net/io/dot_writer.hpp"
#include "net_text.hpp"
#include "two_robot_deadlock.hpp"

namespace cellnet::net {
namespace {

class WitnessDrawing : public ::testing::Test {
 protected:
  WitnessDrawing() : net_(test::compile_text(test::TWO_ROBOT_DEADLOCK)) {}
  std::shared_ptr<const CompiledNet> net_;
};

TEST_F(WitnessDrawing, WithNothingToShowItIsThePlainDrawing) {
  EXPECT_EQ(to_dot(*net_, DotHighlight{}), to_dot(*net_));
}

TEST_F(WitnessDrawing, TheWitnessesTransitionsAreNumberedInFiringOrderAndItsArcsBold) {
  const std::string dot = to_dot(*net_, {{"r1_takeA", "r2_takeB"}, {{"r1_hasA", 1}, {"r2_hasB", 1}}, "dead"});
  EXPECT_NE(dot.find("\"t:r1_takeA\" [shape=box, height=0.2, style=filled, fillcolor=\"#fd8d3c\", fontcolor=black, "
                     "label=\"r1_takeA\\n#1\"]"),
            std::string::npos)
      << dot;
  EXPECT_NE(dot.find("label=\"r2_takeB\\n#2\""), std::string::npos) << dot;
  // Off the path: as always.
  EXPECT_NE(dot.find("\"t:r1_release\" [shape=box, height=0.2, style=filled, fillcolor=\"#333333\", fontcolor=white"),
            std::string::npos)
      << dot;
  EXPECT_NE(dot.find("\"p:A\" -> \"t:r1_takeA\" [penwidth=2.5, color=\"#d94801\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"t:r1_takeA\" -> \"p:r1_hasA\" [penwidth=2.5"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"p:A\" -> \"t:r2_takeA\";"), std::string::npos) << dot;
}

TEST_F(WitnessDrawing, TheDeadMarkingIsFilledRedAndTheInitialOneOnlyWrittenBeside) {
  const std::string dot = to_dot(*net_, {{"r1_takeA", "r2_takeB"}, {{"r1_hasA", 1}, {"r2_hasB", 1}}, "dead marking"});
  EXPECT_NE(dot.find("\"p:r1_hasA\" [shape=circle, label=\"r1_hasA\", style=filled, fillcolor=\"#fb6a4a\", penwidth=2]"),
            std::string::npos)
      << dot;
  EXPECT_NE(dot.find("\"p:r1_idle\" [shape=circle, label=\"r1_idle\", xlabel=\"*\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("labelloc=b;\n  label=\"dead marking\";"), std::string::npos) << dot;
}

TEST_F(WitnessDrawing, AMarkingOfSeveralTokensSaysHowMany) {
  const std::string dot = to_dot(*net_, {{}, {{"B", 3}}, ""});
  EXPECT_NE(dot.find("label=\"B\\n3 tokens\", style=filled, fillcolor=\"#fb6a4a\""), std::string::npos) << dot;
}

}  // namespace
}  // namespace cellnet::net
