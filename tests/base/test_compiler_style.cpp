// SPDX-License-Identifier: Apache-2.0
// Diagnostics in the compilers' form (issue 17), which editors' problem matchers read.
#include <gtest/gtest.h>

#include "cellnet/base/compiler_style.hpp"

namespace cellnet::base {
namespace {

TEST(CompilerStyle, ErrorCarriesFileLineColumnAndTheWordError) {
  const Diagnostic sut{{"net.yaml", 3, 18}, "transition 't' input 'b' is not a place of this net"};
  EXPECT_EQ(format_compiler_style(sut), "net.yaml:3:18: error: transition 't' input 'b' is not a place of this net");
}

TEST(CompilerStyle, WarningSaysWarning) {
  const Diagnostic sut{{"net.yaml", 2, 5}, "place 'p' is never marked"};
  EXPECT_EQ(format_compiler_style(sut, Severity::WARNING), "net.yaml:2:5: warning: place 'p' is never marked");
}

TEST(CompilerStyle, UnknownLineAndColumnAreLeftOutAsFormatLeavesThemOut) {
  EXPECT_EQ(format_compiler_style({{"x.pnml", 0, 0}, "cannot open the PNML file"}),
            "x.pnml: error: cannot open the PNML file");
  EXPECT_EQ(format_compiler_style({{"x.pnml", 4, 0}, "m"}), "x.pnml:4: error: m");
}

TEST(CompilerStyle, AListIsOneLinePerDiagnosticInTheOrderFound) {
  Diagnostics sut;
  sut.error({"cell.yaml", 3, 1}, "unknown key 'autostrat'");
  sut.error({"net.yaml", 0, 0}, "cannot open the net file");
  EXPECT_EQ(format_compiler_style(sut), "cell.yaml:3:1: error: unknown key 'autostrat'\nnet.yaml: error: cannot open the net file\n");
  EXPECT_EQ(format_compiler_style(Diagnostics{}), "");
}

}  // namespace
}  // namespace cellnet::base
