// SPDX-License-Identifier: Apache-2.0
// The contest's formula files (issue 18 item 2): the three categories read into conditions, names bound with
// did-you-mean, and every construct outside the reachability fragment refused at its FILE:LINE:COL.
#include <gtest/gtest.h>

#include "cellnet/net/io/mcc_formula_reader.hpp"
#include "cycle_net.hpp"
#include "net_text.hpp"

namespace cellnet::test {
namespace {

/// A property-set of one property whose <formula> holds `formula`, each element on a line of its own.
std::string property_set(const std::string& formula) {
  return "<?xml version=\"1.0\"?>\n<property-set xmlns=\"http://mcc.lip6.fr/\">\n<property>\n<id>M-F-00</id>\n"
         "<formula>\n" + formula + "</formula>\n</property>\n</property-set>\n";
}

/// The first problem reported for `text`, formatted.
std::string first_problem(const std::string& text) {
  const auto result = net::parse_contest_formulas(text, "f.xml");
  return result.ok() ? std::string{} : base::format(result.diagnostics.items().front());
}

TEST(ContestFormulas, ReachabilityFormulasBecomeConditions) {
  const auto sut = net::parse_contest_formulas(
      "<property-set><property><id>a</id><formula><exists-path><finally><conjunction>"
      "<integer-le><tokens-count><place>idle</place><place>busy</place></tokens-count>"
      "<integer-constant>1</integer-constant></integer-le>"
      "<negation><is-fireable><transition>go</transition></is-fireable></negation>"
      "</conjunction></finally></exists-path></formula></property>"
      "<property><id>b</id><formula><all-paths><globally><true/></globally></all-paths></formula></property>"
      "</property-set>",
      "f.xml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  ASSERT_EQ(sut.formulas.size(), 2U);
  const auto& ef = sut.formulas[0];
  EXPECT_EQ(ef.id, "a");
  EXPECT_EQ(ef.kind, net::ContestFormula::Kind::EXISTS_FINALLY);
  ASSERT_EQ(ef.condition.op, net::Condition::Op::AND);
  const auto& le = ef.condition.operands.at(0);
  EXPECT_EQ(le.op, net::Condition::Op::COMPARE);
  EXPECT_EQ(le.compare, net::Condition::Compare::LE);
  ASSERT_EQ(le.left.places.size(), 2U);
  EXPECT_EQ(le.left.places[1].name, "busy");
  EXPECT_EQ(le.right.constant, 1);
  EXPECT_EQ(ef.condition.operands.at(1).operands.at(0).op, net::Condition::Op::ENABLED);
  EXPECT_EQ(sut.formulas[1].kind, net::ContestFormula::Kind::ALL_GLOBALLY);
  EXPECT_EQ(sut.formulas[1].condition.op, net::Condition::Op::TRUE);
}

TEST(ContestFormulas, PlaceBoundSumsItsPlaces) {
  const auto sut = net::parse_contest_formulas(
      property_set("<place-bound>\n<place>idle</place>\n<place>busy</place>\n</place-bound>\n"), "f.xml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  ASSERT_EQ(sut.formulas.size(), 1U);
  EXPECT_EQ(sut.formulas[0].kind, net::ContestFormula::Kind::PLACE_BOUND);
  EXPECT_EQ(sut.formulas[0].bound.places.size(), 2U);
}

TEST(ContestFormulas, NamesBindToTheNetWithDidYouMean) {
  auto sut = net::parse_contest_formulas(
      property_set("<exists-path>\n<finally>\n<is-fireable>\n<transition>goo</transition>\n</is-fireable>\n"
                   "</finally>\n</exists-path>\n"),
      "f.xml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  base::Diagnostics d;
  EXPECT_FALSE(net::bind_contest_formulas(sut.formulas, *compile_text(CYCLE_NET), d));
  const std::string message = d.to_string();
  EXPECT_NE(message.find("f.xml:9:1"), std::string::npos) << message;
  EXPECT_NE(message.find("no transition 'goo'"), std::string::npos) << message;
  EXPECT_NE(message.find("go"), std::string::npos) << message;

  auto bound = net::parse_contest_formulas(property_set("<place-bound>\n<place>idle</place>\n</place-bound>\n"),
                                           "f.xml");
  base::Diagnostics none;
  ASSERT_TRUE(net::bind_contest_formulas(bound.formulas, *compile_text(CYCLE_NET), none)) << none.to_string();
  EXPECT_EQ(bound.formulas[0].bound.places[0].id, 0U);
}

TEST(ContestFormulas, NestedTemporalOperatorsAreRefusedAtTheirPlace) {
  const std::string problem = first_problem(property_set(
      "<all-paths>\n<globally>\n<exists-path>\n<finally>\n<true/>\n</finally>\n</exists-path>\n</globally>\n"
      "</all-paths>\n"));
  EXPECT_NE(problem.find("f.xml:8:1"), std::string::npos) << problem;
  EXPECT_NE(problem.find("<exists-path> is not part of the reachability fragment"), std::string::npos) << problem;
}

TEST(ContestFormulas, MalformedInputIsRefusedWithAMessage) {
  EXPECT_NE(first_problem("<pnml/>").find("expected <property-set>"), std::string::npos);
  EXPECT_NE(first_problem("<property-set><property>").find("f.xml:1:"), std::string::npos);
  EXPECT_NE(first_problem(property_set("<all-paths>\n<finally>\n<true/>\n</finally>\n</all-paths>\n"))
                .find("expected all-paths/globally"),
            std::string::npos);
  EXPECT_NE(first_problem(property_set("<exists-path>\n<finally>\n<integer-le>\n<integer-constant>x"
                                       "</integer-constant>\n<integer-constant>1</integer-constant>\n"
                                       "</integer-le>\n</finally>\n</exists-path>\n"))
                .find("'x' is no integer"),
            std::string::npos);
  EXPECT_NE(first_problem(property_set("<exists-path>\n<finally>\n<negation/>\n</finally>\n</exists-path>\n"))
                .find("<negation> needs one operand"),
            std::string::npos);
  EXPECT_NE(first_problem(property_set("<place-bound/>\n")).find("names no place"), std::string::npos);
  EXPECT_NE(first_problem("<property-set><property><formula><true/></formula></property></property-set>")
                .find("has no <id>"),
            std::string::npos);
}

TEST(ContestFormulas, AMissingFileIsReported) {
  const auto sut = net::read_contest_formulas_file("/nonexistent/formulas.xml");
  ASSERT_FALSE(sut.ok());
  EXPECT_NE(sut.diagnostics.to_string().find("cannot open the formula file"), std::string::npos);
}

}  // namespace
}  // namespace cellnet::test
