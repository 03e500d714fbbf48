// SPDX-License-Identifier: Apache-2.0
// The SDK's parameter table and its one parser: unknown keys, ill-typed values, defaults, every type.
#include "cellnet/plugin/params.hpp"

#include <gtest/gtest.h>

#include <string>

namespace cellnet::plugin {
namespace {

const ParamSpec TABLE[] = {
    {.name = "speed", .type = ParamType::NUMBER, .default_value = "1.5", .help = "mm/s", .min = 0, .max = 10},
    {.name = "count", .type = ParamType::INTEGER, .default_value = "3", .help = "how many", .min = 1},
    {.name = "interval", .type = ParamType::SECONDS, .default_value = "0.5", .help = "a wait"},
    {.name = "verbose", .type = ParamType::BOOL, .default_value = "false", .help = "log more"},
    {.name = "label", .type = ParamType::STRING, .help = "a name"},
    {.name = "map", .type = ParamType::PATH, .help = "a file"},
    {.name = "home", .type = ParamType::NUMBERS, .help = "x y z", .count = 3},
    {.name = "role", .type = ParamType::CHOICE, .default_value = "left", .help = "which side", .choices = "left|right"},
    {.name = "duration.*", .type = ParamType::SECONDS, .help = "duration.COMMAND"},
};

/// The message of the one problem `params` has against TABLE (a test failure when there is not exactly one).
std::string the_problem(const Params& params) {
  const auto read = check_params(TABLE, params);
  EXPECT_EQ(read.problems.size(), 1U) << read.message();
  return read.problems.empty() ? "" : read.problems[0].message;
}

TEST(ParamParser, UnknownParameterIsRefusedWithASuggestion) {
  const auto sut = check_params(TABLE, {{"intervall", "2"}});
  ASSERT_EQ(sut.problems.size(), 1U);
  EXPECT_EQ(sut.problems[0].key, "intervall");
  EXPECT_EQ(sut.problems[0].message, "unknown parameter 'intervall' (did you mean 'interval'?)");
}

TEST(ParamParser, MisspeltFamilyIsSuggestedWithTheMemberWritten) {
  EXPECT_EQ(the_problem({{"durashun.GRASP", "2"}}),
            "unknown parameter 'durashun.GRASP' (did you mean 'duration.GRASP'?)");
}

TEST(ParamParser, UnknownParameterNearNoNameSaysWhereTheyAreListed) {
  EXPECT_EQ(the_problem({{"zzz", "2"}}),
            "unknown parameter 'zzz' (`cellnet device --plugin LIB --describe` lists the parameters)");
}

TEST(ParamParser, IllTypedValueIsRefusedNamingTheKeyTheTypeAndTheValue) {
  const auto sut = check_params(TABLE, {{"interval", "soon"}});
  ASSERT_EQ(sut.problems.size(), 1U);
  EXPECT_EQ(sut.problems[0].key, "interval");
  EXPECT_EQ(sut.problems[0].message, "parameter 'interval' must be a number of seconds >= 0, not 'soon'");
}

TEST(ParamParser, ValueOutsideItsRangeIsRefusedWithTheRange) {
  const auto sut = check_params(TABLE, {{"speed", "12"}, {"count", "0"}});
  ASSERT_EQ(sut.problems.size(), 2U);
  EXPECT_EQ(sut.problems[0].message, "parameter 'count' must be a whole number >= 1, not '0'");
  EXPECT_EQ(sut.problems[1].message, "parameter 'speed' must be a number from 0 to 10, not '12'");
}

TEST(ParamParser, EveryProblemIsReportedAtOnce) {
  const auto sut = check_params(TABLE, {{"speed", "fast"}, {"colour", "red"}, {"verbose", "maybe"}});
  EXPECT_EQ(sut.problems.size(), 3U);
  EXPECT_FALSE(sut.ok());
}

TEST(ParamParser, DefaultsFillTheParametersNotGiven) {
  const auto sut = check_params(TABLE, {});
  ASSERT_TRUE(sut.ok()) << sut.message();
  EXPECT_EQ(sut.values.number("speed"), 1.5);
  EXPECT_EQ(sut.values.integer("count"), 3);
  EXPECT_EQ(sut.values.number("interval"), 0.5);
  EXPECT_FALSE(sut.values.flag("verbose"));
  EXPECT_EQ(sut.values.text("role"), "left");
}

TEST(ParamParser, GivenValueWinsOverTheDefault) {
  const auto sut = check_params(TABLE, {{"speed", "2.25"}});
  ASSERT_TRUE(sut.ok()) << sut.message();
  EXPECT_EQ(sut.values.number("speed"), 2.25);
}

TEST(ParamParser, ParameterWithoutDefaultHasNoValueUnlessGiven) {
  const auto sut = check_params(TABLE, {});
  EXPECT_FALSE(sut.values.has("label"));
  EXPECT_THROW((void)sut.values.text("label"), std::out_of_range);
}

TEST(ParamParser, EveryTypeReadsItsText) {
  const auto sut = check_params(TABLE, {{"speed", "-0"},
                                        {"count", "42"},
                                        {"interval", "2.5"},
                                        {"verbose", "yes"},
                                        {"label", "left gripper"},
                                        {"map", "/floor/map.txt"},
                                        {"home", "1, 2 3"},
                                        {"role", "right"}});
  ASSERT_TRUE(sut.ok()) << sut.message();
  EXPECT_EQ(sut.values.number("speed"), 0);
  EXPECT_EQ(sut.values.integer("count"), 42);
  EXPECT_EQ(sut.values.number("interval"), 2.5);
  EXPECT_TRUE(sut.values.flag("verbose"));
  EXPECT_EQ(sut.values.text("label"), "left gripper");
  EXPECT_EQ(sut.values.text("map"), "/floor/map.txt");
  EXPECT_EQ(sut.values.numbers("home"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(sut.values.text("role"), "right");
}

TEST(ParamParser, ValuesOfTheWrongShapeAreRefused) {
  const std::pair<const char*, const char*> wrong[] = {
      {"speed", "1.5mm"}, {"speed", "nan"}, {"count", "2.5"}, {"count", ""},    {"interval", "-1"},
      {"verbose", "2"},   {"home", "1 2"},  {"home", "1 x 3"}, {"role", "up"}, {"duration.MOVE", "-3"}};
  for (const auto& [key, text] : wrong) {
    const auto sut = check_params(TABLE, {{key, text}});
    ASSERT_EQ(sut.problems.size(), 1U) << key << "=" << text;
    EXPECT_EQ(sut.problems[0].key, key);
    EXPECT_NE(sut.problems[0].message.find(std::string("'") + text + "'"), std::string::npos) << sut.problems[0].message;
  }
}

TEST(ParamParser, NumbersOfTheWrongCountAreRefusedWithTheCount) {
  EXPECT_EQ(the_problem({{"home", "1 2"}}),
            "parameter 'home' must be 3 numbers separated by spaces or commas, not '1 2'");
}

TEST(ParamParser, ChoiceOutsideItsWordsIsRefusedListingThem) {
  EXPECT_EQ(the_problem({{"role", "middle"}}),
            "parameter 'role' must be one of left, right, not 'middle'");
}

TEST(ParamParser, FamilyMembersAreReadAsTheFamilyDeclares) {
  const auto sut = check_params(TABLE, {{"duration.GRASP", "2"}, {"duration.MOVE", "0.5"}});
  ASSERT_TRUE(sut.ok()) << sut.message();
  EXPECT_EQ(sut.values.members("duration.*"), (std::vector<std::string>{"GRASP", "MOVE"}));
  EXPECT_EQ(sut.values.number("duration.GRASP"), 2);
}

TEST(ParamParser, HostKeysAreNeverUnknown) {
  const auto sut = check_params(TABLE, {{"backend", "sim"}, {"cell", "c"}, {"config_dir", "/x"}, {"world.parts", "3"}});
  EXPECT_TRUE(sut.ok()) << sut.message();
}

TEST(ParamParser, RelativePathIsNamedFromTheConfigurationFolder) {
  const auto sut = check_params(TABLE, {{"map", "maps/floor.txt"}, {"config_dir", "/cells/a"}});
  ASSERT_TRUE(sut.ok()) << sut.message();
  EXPECT_EQ(sut.values.text("map"), "/cells/a/maps/floor.txt");
}

TEST(ParamParser, TableWithABadDefaultIsReportedAsThePluginsMistake) {
  const ParamSpec table[] = {{.name = "speed", .type = ParamType::NUMBER, .default_value = "quick"}};
  const auto sut = check_params(table, {});
  ASSERT_EQ(sut.problems.size(), 1U);
  EXPECT_EQ(sut.problems[0].message, "the plugin's default: parameter 'speed' must be a number, not 'quick'");
}

TEST(ParamParser, ReadParamsGivesTheValuesOrEveryProblemInOneLine) {
  std::string error;
  EXPECT_TRUE(read_params(TABLE, {{"speed", "3"}}, error));
  EXPECT_FALSE(read_params(TABLE, {{"speed", "x"}, {"count", "y"}}, error));
  EXPECT_EQ(error, "parameter 'count' must be a whole number >= 1, not 'y'; parameter 'speed' must be a number from 0 to "
                   "10, not 'x'");
}

TEST(ParamParser, SpecCrossesTheCAbiUnchanged) {
  const ParamSpec sut = from_c_spec(to_c_spec(TABLE[7]));
  EXPECT_STREQ(sut.name, "role");
  EXPECT_EQ(sut.type, ParamType::CHOICE);
  EXPECT_STREQ(sut.default_value, "left");
  EXPECT_STREQ(sut.choices, "left|right");
  EXPECT_EQ(sut.min, TABLE[7].min);
}

TEST(ParamParser, OneCommandValueIsReadAsItsSpecDeclares) {
  std::string error;
  const auto sut = parse_value(TABLE[2], "interval", "1.25", error);
  ASSERT_TRUE(sut);
  EXPECT_EQ(sut->number, 1.25);
  EXPECT_FALSE(parse_value(TABLE[2], "interval", "later", error));
  EXPECT_EQ(error, "parameter 'interval' must be a number of seconds >= 0, not 'later'");
}

}  // namespace
}  // namespace cellnet::plugin
