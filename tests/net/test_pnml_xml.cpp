// SPDX-License-Identifier: Apache-2.0
// PNML's XML through expat (issue 17): encodings, invalid UTF-8, well-formedness errors and entity attacks are
// refused with FILE:LINE:COL, and whatever the reader says can be written as JSON.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cellnet/net/io/pnml_reader.hpp"

namespace cellnet::net {
namespace {

const std::string NET_BODY =
    "<pnml><net id=\"n\" type=\"http://www.pnml.org/version-2009/grammar/ptnet\"><name><text>NAME</text></name>"
    "<page id=\"pg\"><place id=\"p\"/></page></net></pnml>\n";

std::string net_named(const std::string& name, const std::string& declaration = "<?xml version=\"1.0\"?>\n") {
  std::string body = NET_BODY;
  body.replace(body.find("NAME"), 4, name);
  return declaration + body;
}

std::string first_error(const LoadResult& r) {
  return r.diagnostics.items().empty() ? std::string{} : base::format(r.diagnostics.items().front());
}

std::string read_corpus(const std::string& name) {
  std::ifstream in(std::string(CELLNET_SOURCE_DIR) + "/tests/fuzz/corpus/pnml_reader/" + name, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(PnmlXml, EntityAttacksOfTheFuzzCorpusAreRefusedAtTheirDoctype) {
  for (const char* name : {"attack_billion_laughs.pnml", "attack_quadratic_blowup.pnml",
                           "attack_external_entity.pnml", "attack_parameter_entity.pnml",
                           "attack_external_dtd.pnml"}) {
    const std::string text = read_corpus(name);
    ASSERT_FALSE(text.empty()) << name;
    auto sut = parse_pnml(text, name);
    EXPECT_FALSE(sut.ok()) << name;
    ASSERT_EQ(sut.diagnostics.items().size(), 1U) << name;
    EXPECT_EQ(first_error(sut).rfind(std::string(name) + ":2:1: XML: DOCTYPE declarations are not supported", 0),
              0U)
        << first_error(sut);
  }
}

TEST(PnmlXml, WellFormednessErrorsCarryLineAndColumn) {
  struct Case {
    std::string text;
    std::string expected;  // the start of the first diagnostic
  };
  const Case cases[] = {
      {"<pnml>\n<net id=\"n\" type=\"ptnet\"><page id=\"p\">\n<place id=\"a\">\n</page></net></pnml>\n",
       "x.pnml:4:1: XML: mismatched tag: </page> closes <place> opened on line 3"},
      {"<pnml>\n  <net id=\"n\" type=\"ptnet\">\n", "x.pnml:3:1: XML: no element found: element <net> opened on line 2"},
      {"<pnml>\n <net id=\"n\" a=1/></pnml>", "x.pnml:2:16: XML: not well-formed"},
      {"<pnml>&bogus;</pnml>", "x.pnml:1:7: XML: undefined entity"},
      {"<pnml>&#0;</pnml>", "x.pnml:1:7: XML: reference to invalid character number"},
      {"<pnml a='1' a='2'/>", "x.pnml:1:13: XML: duplicate attribute"},
      {"<pnml/><pnml/>", "x.pnml:1:8: XML: junk after document element"},
      {std::string("<pnml>a\0b</pnml>", 16), "x.pnml:1:8: XML: not well-formed (invalid token): a NUL character"},
      {"", "x.pnml:1:1: XML: no element found"},
  };
  for (const auto& c : cases) {
    auto sut = parse_pnml(c.text, "x.pnml");
    EXPECT_FALSE(sut.ok()) << c.text;
    EXPECT_EQ(first_error(sut).rfind(c.expected, 0), 0U) << first_error(sut) << "\n  expected: " << c.expected;
  }
}

TEST(PnmlXml, InvalidUtf8IsRefusedWhereItStands) {
  auto sut = parse_pnml(net_named("caf\xC3"), "bad.pnml");
  EXPECT_FALSE(sut.ok());
  EXPECT_EQ(first_error(sut).rfind("bad.pnml:2:", 0), 0U) << first_error(sut);
  EXPECT_NE(first_error(sut).find("invalid UTF-8"), std::string::npos) << first_error(sut);
  // An overlong encoding and a surrogate are not UTF-8 either.
  EXPECT_FALSE(parse_pnml(net_named("\xC0\xAF"), "x.pnml").ok());
  EXPECT_FALSE(parse_pnml(net_named("\xED\xA0\x80"), "x.pnml").ok());
}

TEST(PnmlXml, DeclaredEncodingsOtherThanUtf8AsciiAndLatin1AreRefused) {
  auto sut = parse_pnml(net_named("x", "<?xml version=\"1.0\" encoding=\"windows-1252\"?>\n"), "w.pnml");
  EXPECT_FALSE(sut.ok());
  EXPECT_EQ(first_error(sut).rfind("w.pnml:1:1: XML: encoding 'windows-1252' is not supported", 0), 0U)
      << first_error(sut);
  auto utf16 = parse_pnml(read_corpus("encoding_utf16_declared.pnml"), "u.pnml");
  EXPECT_FALSE(utf16.ok());
  EXPECT_NE(first_error(utf16).find("UTF-16"), std::string::npos) << first_error(utf16);
  auto declared16 = parse_pnml(net_named("x", "<?xml version=\"1.0\" encoding=\"UTF-16\"?>\n"), "d.pnml");
  EXPECT_FALSE(declared16.ok());
  EXPECT_NE(first_error(declared16).find("encoding 'UTF-16' is not supported"), std::string::npos)
      << first_error(declared16);
}

TEST(PnmlXml, Utf8AndItsAliasesAndAsciiAreRead) {
  for (const char* declaration : {"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", "<?xml version='1.0' encoding='utf8'?>\n",
                                  "<?xml version=\"1.0\" encoding=\"US-ASCII\"?>\n", "\xEF\xBB\xBF<?xml version=\"1.0\"?>\n"}) {
    auto sut = parse_pnml(net_named("plain", declaration), "ok.pnml");
    ASSERT_TRUE(sut.ok()) << declaration << sut.diagnostics.to_string();
    EXPECT_EQ(sut.net->name, "plain");
  }
  auto utf8 = parse_pnml(net_named("caf\xC3\xA9"), "ok.pnml");
  ASSERT_TRUE(utf8.ok()) << utf8.diagnostics.to_string();
  EXPECT_EQ(utf8.net->name, "caf\xC3\xA9");
  auto ascii = parse_pnml(net_named("caf\xC3\xA9", "<?xml version=\"1.0\" encoding=\"US-ASCII\"?>\n"), "a.pnml");
  EXPECT_FALSE(ascii.ok());
  EXPECT_EQ(first_error(ascii).rfind("a.pnml:2:", 0), 0U) << first_error(ascii);
}

TEST(PnmlXml, Latin1IsDecodedToUtf8) {
  // Two of the MCC models declare ISO-8859-1; expat decodes it, so the net's text is UTF-8 like any other.
  auto sut = parse_pnml(read_corpus("encoding_latin1.pnml"), "l.pnml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  EXPECT_EQ(sut.net->name, "caf\xC3\xA9");
}

TEST(PnmlXml, PnmlErrorsNameTheColumnOfTheElement) {
  auto sut = parse_pnml("<pnml><net id=\"n\" type=\"ptnet\"><page id=\"pg\">\n  <place/>\n</page></net></pnml>",
                        "c.pnml");
  EXPECT_FALSE(sut.ok());
  EXPECT_EQ(first_error(sut), "c.pnml:2:3: <place> has no id");
}

TEST(PnmlXml, EveryMessageOnHostileInputCanBeWrittenAsJson) {
  std::vector<std::string> inputs = {net_named("\xFF\xFE"), net_named("x\xC3"), "\xFF\xFE<\0p\0",
                                     std::string("<pnml \xC3=\"1\"/>"), "<\xC3\xA9/>", "<pnml>\xF4\x90\x80\x80</pnml>",
                                     read_corpus("invalid_utf8.pnml"), read_corpus("encoding_windows1252.pnml")};
  for (const auto& in : inputs) {
    auto sut = parse_pnml(in, "j.pnml");
    nlohmann::json list = nlohmann::json::array();
    for (const auto& d : sut.diagnostics.items()) list.push_back(d.message);
    EXPECT_NO_THROW((void)list.dump()) << first_error(sut);
    if (sut.net) {
      EXPECT_NO_THROW((void)nlohmann::json(sut.net->name).dump());
    }
  }
}

TEST(PnmlXml, DeepNestingIsRefusedWithItsLevel) {
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<a>";
  auto sut = parse_pnml(deep, "deep.pnml");
  EXPECT_FALSE(sut.ok());
  EXPECT_NE(first_error(sut).find("nested deeper than 200 levels"), std::string::npos) << first_error(sut);
}

}  // namespace
}  // namespace cellnet::net
