// SPDX-License-Identifier: Apache-2.0
// The correctness tier of ../shared/mcc (issue 3): `cellnet analyze --json --semantics pt` must agree exactly
// with the Model Checking Contest's answers on states, edges, deadlock, live, quasi_live and stable_marking.
// The suite is found through CELLNET_MCC_DIR; missing, it fails under CI=true and is skipped otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>

#include "mcc_suite.hpp"

namespace {

using cellnet::test::mcc_dir;
using cellnet::test::under_ci;

struct Answer {
  std::string model;
  std::map<std::string, std::string> fields;
};

std::vector<Answer> correctness_answers() {
  std::vector<Answer> out;
  for (auto& row : cellnet::test::mcc_table("answers.tsv")) {
    if (row["tier"] == "correctness") out.push_back(Answer{row["model"], row});
  }
  return out;
}

TEST(MccSuite, IsPresent) {
  const bool present = std::filesystem::exists(mcc_dir() + "/answers.tsv");
  if (!present && under_ci()) FAIL() << "MCC suite not found at " << mcc_dir() << " (set CELLNET_MCC_DIR)";
  if (!present) GTEST_SKIP() << "MCC suite not found at " << mcc_dir() << " (set CELLNET_MCC_DIR)";
  EXPECT_GE(correctness_answers().size(), 50U);
}

class MccCorrectness : public ::testing::TestWithParam<std::string> {};

/// The contest's answers for `model` when it is there and within the state budget of this tree; else why not.
std::optional<Answer> answer_to_check(const std::string& model, std::string& why_not) {
  const auto answers = correctness_answers();
  auto it = std::find_if(answers.begin(), answers.end(), [&](const Answer& a) { return a.model == model; });
  if (it == answers.end()) {
    why_not = "model " + model + " not found under " + mcc_dir();
    return std::nullopt;
  }
  if (std::stoull(it->fields.at("states")) > cellnet::test::mcc_state_budget()) {
    why_not = "main tree only";
    return std::nullopt;
  }
  return *it;
}

/// Runs `cellnet analyze --json --quiet --semantics pt EXTRA MODEL` and compares with the contest answers.
void expect_contest_answers(const std::string& model, const std::string& extra) {
  const auto answers = correctness_answers();
  auto it = std::find_if(answers.begin(), answers.end(), [&](const Answer& a) { return a.model == model; });
  if (it == answers.end()) {
    if (under_ci()) FAIL() << "model " << model << " not in " << mcc_dir();
    GTEST_SKIP() << "model " << model << " not found under " << mcc_dir();
  }
  const Answer& a = *it;
  if (std::stoull(a.fields.at("states")) > cellnet::test::mcc_state_budget()) {
    GTEST_SKIP() << a.model << " has " << a.fields.at("states") << " states; checked in the main tree only";
  }
  const auto run = cellnet::test::run_analyze_json(extra + " " + cellnet::test::mcc_model_arg(a.model));
  ASSERT_EQ(run.status, 0) << run.command;
  const auto j = nlohmann::json::parse(run.out);
  auto tf = [](const nlohmann::json& v) { return v.is_boolean() ? (v.get<bool>() ? "T" : "F") : "null"; };
  EXPECT_EQ(std::to_string(j["states"].get<std::uint64_t>()), a.fields.at("states"));
  EXPECT_EQ(std::to_string(j["edges"].get<std::uint64_t>()), a.fields.at("edges"));
  EXPECT_EQ(tf(j["safe"]), a.fields.at("one_safe"));
  EXPECT_EQ(tf(j["deadlock"]), a.fields.at("deadlock"));
  EXPECT_EQ(tf(j["live"]), a.fields.at("live"));
  EXPECT_EQ(tf(j["quasi_live"]), a.fields.at("quasi_live"));
  EXPECT_EQ(tf(j["stable_marking"]), a.fields.at("stable_marking"));
  EXPECT_FALSE(j["partial"].get<bool>());
}

TEST_P(MccCorrectness, AnalyzeAgreesWithTheContestAnswers) { expect_contest_answers(GetParam(), ""); }

// Parallel exploration must give the same answers, arc for arc.
TEST_P(MccCorrectness, AnalyzeWithTwoThreadsAgreesWithTheContestAnswers) {
  expect_contest_answers(GetParam(), "--threads 2");
}

/// `analyze --only deadlock` with the stubborn sets (and `--por off`) must find the contest's deadlock answer;
/// the reduced search stores no more states than the full one.
TEST_P(MccCorrectness, DeadlockWithAndWithoutStubbornSetsAgreesWithTheContest) {
  std::string why_not;
  const auto it = answer_to_check(GetParam(), why_not);
  if (!it) GTEST_SKIP() << why_not;
  const auto model = cellnet::test::mcc_model_arg(GetParam());
  // The model first: --only takes every word after it.
  const auto reduced = cellnet::test::run_analyze_json(model + " --reduce off --only deadlock");
  const auto full = cellnet::test::run_analyze_json(model + " --por off --reduce off --only deadlock");
  ASSERT_EQ(reduced.status, 0) << reduced.command;
  ASSERT_EQ(full.status, 0) << full.command;
  const auto r = nlohmann::json::parse(reduced.out);
  const auto f = nlohmann::json::parse(full.out);
  const std::string expected = it->fields.at("deadlock") == "T" ? "true" : "false";
  EXPECT_EQ(r["deadlock"].dump(), expected);
  EXPECT_EQ(f["deadlock"].dump(), expected);
  // The sets give up (and say so by an empty list) only after 4,096 markings where they kept nine in ten.
  if (f["states"].get<std::uint64_t>() < 4096) {
    EXPECT_EQ(r["reductions"], nlohmann::json::array({"stubborn-sets"}));
  }
  EXPECT_TRUE(f["reductions"].empty());
  EXPECT_LE(r["states"].get<std::uint64_t>(), std::stoull(it->fields.at("states")));
  if (expected == "true") {
    EXPECT_FALSE(r["deadlocks"].at(0)["witness"].is_null());
  }
}

/// `analyze --only deadlock` with the structural reduction, alone and with the stubborn sets, must find the
/// contest's deadlock answer, with a witness when there is a deadlock.
TEST_P(MccCorrectness, DeadlockWithStructuralReductionAgreesWithTheContest) {
  std::string why_not;
  const auto it = answer_to_check(GetParam(), why_not);
  if (!it) GTEST_SKIP() << why_not;
  const auto model = cellnet::test::mcc_model_arg(GetParam());
  const std::string expected = it->fields.at("deadlock") == "T" ? "true" : "false";
  for (const char* por : {"off", "on"}) {
    const auto run = cellnet::test::run_analyze_json(model + " --por " + por + " --only deadlock");
    ASSERT_EQ(run.status, 0) << run.command;
    const auto j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j["deadlock"].dump(), expected) << run.command;
    // A dead marking answers the question at once (partial, "answered"); "no" needs the whole reduced space.
    if (expected == "false") {
      EXPECT_FALSE(j["partial"].get<bool>()) << run.command;
    }
    // What the reduction removed is listed exactly when it says it applied.
    const auto& reductions = j["reductions"];
    const bool structural = std::find(reductions.begin(), reductions.end(), "structural") != reductions.end();
    EXPECT_EQ(structural, !j["removed"].is_null()) << run.command;
    if (structural) {
      EXPECT_EQ(j["removed"]["pre_agglomerated"], j["removed"]["pre_agglomerated_places"].size()) << run.command;
    }
    if (expected == "true") {
      EXPECT_FALSE(j["deadlocks"].at(0)["witness"].is_null()) << run.command;
    }
  }
}

TEST(MccSuite, EveryCorrectnessModelIsListed) {
  const auto answers = correctness_answers();
  if (answers.empty()) GTEST_SKIP() << "MCC suite not found at " << mcc_dir();
  for (const auto& a : answers) {
    const auto& models = cellnet::test::mcc_correctness_models();
    EXPECT_NE(std::find(models.begin(), models.end(), a.model), models.end()) << a.model;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, MccCorrectness, ::testing::ValuesIn(cellnet::test::mcc_correctness_models()),
                         cellnet::test::mcc_test_name);

}  // namespace
