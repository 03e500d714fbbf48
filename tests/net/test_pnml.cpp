// SPDX-License-Identifier: Apache-2.0
// PNML in and out (issue 3): the P/T subset, nested pages, read arcs, cellnet's toolspecific data, and
// FILE:LINE:COL messages for malformed input.
#include <gtest/gtest.h>

#include "cellnet/net/load.hpp"
#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/net/io/pnml_writer.hpp"
#include "cellnet/net/io/yaml_reader.hpp"
#include "cellnet/net/io/yaml_writer.hpp"
#include "cellnet/net/validate.hpp"

namespace cellnet::net {
namespace {

constexpr const char* SMALL = R"(<?xml version="1.0"?>
<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">
  <net id="small" type="http://www.pnml.org/version-2009/grammar/ptnet">
    <page id="top">
      <arc id="a1" source="p1" target="t1"><inscription><text>2</text></inscription></arc>
      <place id="p1">
        <name><text>first place</text></name>
        <initialMarking><text> 3 </text></initialMarking>
        <graphics><position x="10.5" y="-20"/></graphics>
      </place>
      <page id="inner">
        <transition id="t1"><graphics><position x="1" y="2"/></graphics></transition>
        <place id="p2"/>
        <place id="r"><initialMarking><text>1</text></initialMarking></place>
      </page>
      <arc id="a2" source="t1" target="p2"/>
      <arc id="a3" source="r" target="t1"/>
      <arc id="a4" source="t1" target="r"/>
      <!-- a comment &amp; not an entity problem -->
    </page>
  </net>
</pnml>
)";

std::string first_error(const LoadResult& r) {
  return r.diagnostics.items().empty() ? std::string{} : base::format(r.diagnostics.items().front());
}

TEST(Pnml, ReadsPlacesTransitionsArcsAcrossNestedPages) {
  auto sut = parse_pnml(SMALL, "small.pnml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  const Net& net = *sut.net;
  EXPECT_EQ(net.name, "small");
  EXPECT_EQ(net.semantics, Semantics::PT);
  ASSERT_EQ(net.places.size(), 3U);
  const Place* p1 = net.find_place("p1");
  ASSERT_NE(p1, nullptr);
  EXPECT_EQ(p1->tokens, 3U);
  EXPECT_EQ(p1->label, "first place");
  ASSERT_TRUE(p1->position);
  EXPECT_DOUBLE_EQ(p1->position->x, 10.5);
  EXPECT_DOUBLE_EQ(p1->position->y, -20);
  const Transition* t1 = net.find_transition("t1");
  ASSERT_NE(t1, nullptr);
  ASSERT_EQ(t1->inputs.size(), 1U);
  EXPECT_EQ(t1->inputs[0].place, "p1");
  EXPECT_EQ(t1->inputs[0].weight, 2U);
  ASSERT_EQ(t1->outputs.size(), 1U);
  EXPECT_EQ(t1->outputs[0].place, "p2");
  ASSERT_EQ(t1->reads.size(), 1U) << "a side loop with equal weights is a read arc";
  EXPECT_EQ(t1->reads[0].place, "r");
  EXPECT_TRUE(validate(net).ok()) << validate(net).to_string();
}

TEST(Pnml, RoundTripKeepsWeightsReadArcsMarkingsPositionsAndCellnetData) {
  auto first = parse_pnml(SMALL, "small.pnml");
  ASSERT_TRUE(first.ok());
  Net net = *first.net;
  net.places[0].capacity = 5;
  net.places[0].controller = "arm";
  net.places[1].mutex = true;
  ActionBinding action;
  action.device = "arm";
  action.command = "MOVE";
  action.timeout_s = 2.5;
  action.params["speed"] = "fast & <safe>";
  net.places[2].action = action;
  net.transitions[0].permissive.push_back(GateRef{"vision.part_present", {}});
  net.transitions[0].inhibitive.push_back(GateRef{"place:p2", {}});
  net.transitions[0].priority = 3;
  net.semantics_given = true;
  const std::string text = to_pnml(net);
  auto sut = parse_pnml(text, "again.pnml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string() << text;
  const Net& back = *sut.net;
  ASSERT_EQ(back.places.size(), net.places.size());
  for (std::size_t i = 0; i < net.places.size(); ++i) {
    const Place& a = net.places[i];
    const Place* b = back.find_place(a.id);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->tokens, a.tokens);
    EXPECT_EQ(b->capacity, a.capacity);
    EXPECT_EQ(b->controller, a.controller);
    EXPECT_EQ(b->mutex, a.mutex);
    EXPECT_EQ(b->label, a.label);
    EXPECT_EQ(b->position.has_value(), a.position.has_value());
    EXPECT_EQ(b->action.has_value(), a.action.has_value());
  }
  const Place* r = back.find_place("r");
  ASSERT_TRUE(r->action);
  EXPECT_EQ(r->action->params.at("speed"), "fast & <safe>");
  EXPECT_DOUBLE_EQ(*r->action->timeout_s, 2.5);
  const Transition* t1 = back.find_transition("t1");
  ASSERT_EQ(t1->reads.size(), 1U);
  EXPECT_EQ(t1->inputs[0].weight, 2U);
  ASSERT_EQ(t1->permissive.size(), 1U);
  EXPECT_EQ(t1->permissive[0].text, "vision.part_present");
  ASSERT_EQ(t1->inhibitive.size(), 1U);
  EXPECT_EQ(t1->inhibitive[0].text, "place:p2");
  EXPECT_EQ(t1->priority, 3);
  EXPECT_EQ(back.semantics, Semantics::PT);
  EXPECT_TRUE(back.semantics_given);
}

TEST(Pnml, ImportToYamlAndBackGivesTheSameNet) {
  auto first = parse_pnml(SMALL, "small.pnml");
  ASSERT_TRUE(first.ok());
  first.net->semantics_given = true;
  const std::string yaml = to_yaml(*first.net);
  auto sut = parse_net_yaml(yaml, "small.yaml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string() << yaml;
  EXPECT_TRUE(validate(*sut.net).ok()) << validate(*sut.net).to_string() << yaml;
  EXPECT_EQ(sut.net->semantics, Semantics::PT);
  EXPECT_EQ(to_pnml(*sut.net), to_pnml(*first.net));
}

TEST(Pnml, BadXmlIsRefusedWithItsLineAndColumn) {
  auto sut = parse_pnml("<pnml>\n<net type=\"ptnet\">\n<page id=\"x\">\n</net>\n</pnml>\n", "bad.pnml");
  EXPECT_FALSE(sut.net);
  EXPECT_EQ(first_error(sut).rfind("bad.pnml:4:1: XML: mismatched tag", 0), 0U) << first_error(sut);
}

TEST(Pnml, ArcToAnUnknownNodeIsRefused) {
  auto sut = parse_pnml(R"(<pnml><net id="n" type="ptnet"><page id="pg">
<place id="p"/>
<arc id="a" source="p" target="ghost"/>
</page></net></pnml>)",
                        "arc.pnml");
  EXPECT_FALSE(sut.net);
  EXPECT_NE(first_error(sut).find("arc.pnml:3:1: arc 'a' ends at 'ghost'"), std::string::npos) << first_error(sut);
}

TEST(Pnml, NegativeMarkingIsRefused) {
  auto sut = parse_pnml(R"(<pnml><net id="n" type="ptnet"><page id="pg">
<place id="p"><initialMarking><text>-1</text></initialMarking></place>
</page></net></pnml>)",
                        "neg.pnml");
  EXPECT_FALSE(sut.net);
  EXPECT_NE(first_error(sut).find("neg.pnml:2:15: negative initial marking"), std::string::npos) << first_error(sut);
}

TEST(Pnml, ColouredNetIsRefused) {
  auto sut = parse_pnml(R"(<pnml>
<net id="n" type="http://www.pnml.org/version-2009/grammar/symmetricnet"><page id="pg"/></net></pnml>)",
                        "col.pnml");
  EXPECT_FALSE(sut.net);
  EXPECT_NE(first_error(sut).find("col.pnml:2:1: coloured"), std::string::npos) << first_error(sut);
}

TEST(Pnml, ArcBetweenTwoPlacesAndDuplicateIdsAreRefused) {
  auto sut = parse_pnml(R"(<pnml><net id="n" type="ptnet"><page id="pg">
<place id="p"/><place id="q"/><place id="q"/>
<arc id="a" source="p" target="q"/>
</page></net></pnml>)",
                        "two.pnml");
  EXPECT_FALSE(sut.net);
  const std::string all = sut.diagnostics.to_string();
  EXPECT_NE(all.find("duplicate id 'q'"), std::string::npos) << all;
  EXPECT_NE(all.find("joins two places"), std::string::npos) << all;
}

TEST(Pnml, HostileInputNeverCrashes) {
  const char* inputs[] = {"", "<", "<pnml", "<pnml></pnml>", "<?xml", "<!DOCTYPE x><pnml/>", "<pnml>&bogus;</pnml>",
                          "<pnml><net type='ptnet'><page><place id='p'><initialMarking><text>99999999999999999999"
                          "</text></initialMarking></place></page></net></pnml>",
                          "<a b='1' b='2'/>", "<pnml><![CDATA[x</pnml>", "<pnml>&#0;</pnml>", "\xEF\xBB\xBF<pnml/>"};
  for (const char* in : inputs) {
    auto sut = parse_pnml(in, "x.pnml");
    EXPECT_FALSE(sut.ok()) << in;
  }
  std::string deep;
  for (int i = 0; i < 10000; ++i) deep += "<a>";
  EXPECT_FALSE(parse_pnml(deep, "deep.pnml").ok());
}

TEST(Pnml, ReadNetFileDispatchesOnTheExtension) {
  auto sut = read_net_file("/nonexistent/dir/x.pnml");
  EXPECT_FALSE(sut.ok());
}

}  // namespace
}  // namespace cellnet::net
