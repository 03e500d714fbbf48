// SPDX-License-Identifier: Apache-2.0
// The condition language of `properties:` (issue 18): parsing with FILE:LINE:COL errors, binding with
// did-you-mean, evaluation on markings and enabled sets, and the section in the YAML reader and writer.
#include <gtest/gtest.h>

#include "cellnet/net/condition.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "cellnet/net/load.hpp"
#include "net_text.hpp"
#include "test_paths.hpp"

namespace cellnet::test {
namespace {

const char* const NET = R"(net: props
places:
  - {id: idle, tokens: 1}
  - busy
  - {id: free, tokens: 2, capacity: 2}
transitions:
  - {id: go, in: [idle, free], out: [busy]}
  - {id: back, in: [busy], out: [idle, free]}
)";

/// Parses and binds `text` against NET; fails the test on any problem.
net::Condition bound(const std::string& text) {
  base::Diagnostics d;
  auto c = net::parse_condition(text, base::SourceLocation{"f.yaml", 3, 10}, d);
  EXPECT_TRUE(c.has_value()) << d.to_string();
  if (!c) return {};
  EXPECT_TRUE(net::bind_condition(*c, *compile_text(NET), "p", d)) << d.to_string();
  return *c;
}

/// The first problem parse_condition reports for `text` written at f.yaml:3:10.
std::string parse_error(const std::string& text) {
  base::Diagnostics d;
  EXPECT_FALSE(net::parse_condition(text, base::SourceLocation{"f.yaml", 3, 10}, d).has_value());
  return d.ok() ? std::string{} : base::format(d.items().front());
}

/// Evaluates with marking {idle, busy, free} and transition `go` (0) enabled when `go_enabled`.
bool holds(const std::string& text, std::uint32_t idle, std::uint32_t busy, std::uint32_t free, bool go_enabled) {
  const auto sut = bound(text);
  const std::uint32_t m[3] = {idle, busy, free};
  return net::evaluate(sut, m, [&](net::TransitionId t) { return t == 0 && go_enabled; });
}

TEST(Condition, BarePlaceMeansMarked) {
  EXPECT_TRUE(holds("idle", 1, 0, 0, false));
  EXPECT_FALSE(holds("busy", 1, 0, 0, false));
}

TEST(Condition, SumsComparisonsAndConnectivesEvaluate) {
  EXPECT_TRUE(holds("idle + busy == 1 and free >= 2", 1, 0, 2, false));
  EXPECT_FALSE(holds("idle + busy == 1 and free >= 2", 1, 0, 1, false));
  EXPECT_TRUE(holds("not busy or free < 1", 1, 0, 2, false));
  EXPECT_TRUE(holds("(idle || busy) && !(free != 2)", 0, 1, 2, false));
  EXPECT_TRUE(holds("free + 1 > 2", 0, 0, 2, false));
  EXPECT_TRUE(holds("true and not false", 0, 0, 0, false));
}

TEST(Condition, EnabledAsksTheEnabledSet) {
  EXPECT_TRUE(holds("enabled(go)", 1, 0, 2, true));
  EXPECT_FALSE(holds("enabled(go)", 1, 0, 2, false));
  EXPECT_TRUE(holds("enabled(back, go)", 1, 0, 2, true));
  EXPECT_TRUE(net::uses_enabling(bound("idle and enabled(go)")));
  EXPECT_FALSE(net::uses_enabling(bound("idle and busy")));
}

TEST(Condition, SyntaxErrorsNameTheColumn) {
  EXPECT_EQ(parse_error("idle and"), "f.yaml:3:18: expected a place id, a number, `(`, `not`, `enabled(T)`, `true` or "
                                     "`false`, found 'end of the condition'");
  EXPECT_EQ(parse_error("idle busy"), "f.yaml:3:15: unexpected 'busy' after the condition (expected `and`, `or` or "
                                      "the end)");
  EXPECT_EQ(parse_error("(idle"), "f.yaml:3:15: expected `)`, found 'end of the condition'");
  EXPECT_EQ(parse_error("3"), "f.yaml:3:10: a number alone is no condition (compare it: `P >= 3`)");
  EXPECT_EQ(parse_error("1 < idle < 3"), "f.yaml:3:19: comparisons do not chain: join them with `and`");
  EXPECT_EQ(parse_error(""), "f.yaml:3:10: the condition is empty");
  EXPECT_EQ(parse_error("idle & busy"), "f.yaml:3:15: unexpected '&' after the condition (expected `and`, `or` or "
                                        "the end)");
}

TEST(Condition, DeepNestingIsRefusedNotOverflowed) {
  const std::string deep = std::string(5000, '(') + "idle" + std::string(5000, ')');
  EXPECT_NE(parse_error(deep).find("nested too deeply"), std::string::npos);
  const std::string nots(20000, '!');
  EXPECT_NE(parse_error(nots + "idle").find("nested too deeply"), std::string::npos);
}

TEST(Condition, UnknownNamesGetADidYouMean) {
  base::Diagnostics d;
  auto c = net::parse_condition("idl and enabled(bak) and go", base::SourceLocation{"f.yaml", 3, 10}, d);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(net::bind_condition(*c, *compile_text(NET), "p", d));
  ASSERT_EQ(d.items().size(), 3U) << d.to_string();
  EXPECT_EQ(base::format(d.items()[0]), "f.yaml:3:10: property 'p': no place 'idl' (did you mean 'idle'?)");
  EXPECT_EQ(base::format(d.items()[1]), "f.yaml:3:26: property 'p': no transition 'bak' (did you mean 'back'?)");
  EXPECT_EQ(base::format(d.items()[2]),
            "f.yaml:3:35: property 'p': no place 'go' ('go' is a transition: write enabled(go) for \"it can fire\")");
}

TEST(ConditionInNetFile, LoadReportsTheConditionsLineAndColumn) {
  const auto dir = scratch_dir();
  write_file(dir, "n.yaml", std::string(NET) + "properties:\n  - {name: p, never: \"idle and bsy\"}\n");
  const auto loaded = net::load_net((dir / "n.yaml").string());
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.diagnostics.items().front().where.line, 10);
  EXPECT_EQ(loaded.diagnostics.items().front().where.column, 32);
  EXPECT_NE(loaded.diagnostics.to_string().find("no place 'bsy' (did you mean 'busy'?)"), std::string::npos)
      << loaded.diagnostics.to_string();
}

TEST(ConditionInNetFile, APropertyNeedsOneKindAndAUniqueName) {
  EXPECT_NE(problems_of(std::string(NET) + "properties:\n  - {name: p, never: idle, always: busy}\n")
                .find("needs exactly one of `never:`, `always:` or `reachable:`"),
            std::string::npos);
  EXPECT_NE(problems_of(std::string(NET) + "properties:\n  - {name: p, sometimes: idle}\n").find("sometimes"),
            std::string::npos);
  const auto dir = scratch_dir();
  write_file(dir, "n.yaml", std::string(NET) + "properties:\n  - {name: p, never: idle}\n  - {name: p, never: busy}\n");
  const auto loaded = net::load_net((dir / "n.yaml").string());
  EXPECT_NE(loaded.diagnostics.to_string().find("duplicate property 'p' (first declared at line 10)"),
            std::string::npos)
      << loaded.diagnostics.to_string();
}

TEST(ConditionInNetFile, WriterKeepsTheProperties) {
  const auto text = std::string(NET) + "properties:\n  - {name: p, always: \"idle + busy == 1\"}\n";
  const auto net = net_from_text(text);
  ASSERT_EQ(net.properties.size(), 1U);
  const auto again = net_from_text(net::to_yaml(net));
  ASSERT_EQ(again.properties.size(), 1U);
  EXPECT_EQ(again.properties[0].name, "p");
  EXPECT_EQ(again.properties[0].kind, net::PropertyKind::ALWAYS);
  EXPECT_EQ(again.properties[0].condition, "idle + busy == 1");
}

}  // namespace
}  // namespace cellnet::test
