// SPDX-License-Identifier: Apache-2.0
// The vocabulary under everything: diagnostics, suggestions, quoting, paths, the one hash.
#include <gtest/gtest.h>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/base/hash.hpp"
#include "cellnet/base/paths.hpp"
#include "cellnet/base/quote.hpp"
#include "cellnet/base/suggest.hpp"

namespace cellnet::base {
namespace {

TEST(Diagnostic, FormatsFileLineColumnAndLeavesOutWhatIsUnknown) {
  EXPECT_EQ(format(Diagnostic{{"cell.yaml", 7, 14}, "unknown key"}), "cell.yaml:7:14: unknown key");
  EXPECT_EQ(format(Diagnostic{{"cell.yaml", 7, 0}, "bad line"}), "cell.yaml:7: bad line");
  EXPECT_EQ(format(Diagnostic{{"cell.yaml", 0, 0}, "cannot read"}), "cell.yaml: cannot read");
}

TEST(Diagnostics, KeepsEveryProblemInOrderOnePerLine) {
  Diagnostics sut;
  EXPECT_TRUE(sut.ok());
  sut.error({"a.yaml", 1, 2}, "first");
  Diagnostics other;
  other.error({"b.yaml", 3, 4}, "second");
  sut.append(other);
  EXPECT_FALSE(sut.ok());
  EXPECT_EQ(sut.to_string(), "a.yaml:1:2: first\nb.yaml:3:4: second\n");
}

TEST(Suggest, NamesTheClosestCandidateWithinAThirdOfTheLength) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
  EXPECT_EQ(did_you_mean("interval", {"intervals", "duration"}), " (did you mean 'intervals'?)");
  EXPECT_EQ(did_you_mean("xyz", {"duration", "interval"}), "") << "nothing close";
  EXPECT_EQ(did_you_mean("a", {"b"}), "") << "a one-letter word is no hint for another";
}

TEST(Hash, IsFnv1a64WithItsPublishedValues) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  EXPECT_EQ(fnv1a64("bar", fnv1a64("foo")), fnv1a64("foobar")) << "pieces hash as one";
  EXPECT_EQ(to_hex(0xaf63dc4c8601ec8cULL), "af63dc4c8601ec8c");
  EXPECT_EQ(to_hex(1), "0000000000000001");
}

TEST(Quote, EscapesQuotesBackslashesAndNewlines) {
  EXPECT_EQ(double_quoted("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
}

TEST(Paths, APathInAFileIsRelativeToThatFile) {
  EXPECT_EQ(resolve_relative("configs/cell.yaml", "../nets/a.yaml"), "nets/a.yaml");
  EXPECT_EQ(resolve_relative("configs/cell.yaml", "/abs/a.yaml"), "/abs/a.yaml");
}

}  // namespace
}  // namespace cellnet::base
