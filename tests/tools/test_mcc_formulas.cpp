// SPDX-License-Identifier: Apache-2.0
// The contest's formulas on the correctness tier of ../shared/mcc (issue 18 item 2): `cellnet analyze
// --formulas` must give the contest's answer to every one of the 48 formulas of each model (formulas.tsv), in
// one search of all three files and with the reachability files alone (where the search stops once each is
// decided), with and without the stubborn-set reduction.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "mcc_suite.hpp"

namespace cellnet::test {
namespace {

const char* const CATEGORIES[] = {"ReachabilityCardinality", "ReachabilityFireability", "UpperBounds"};

/// The contest's answers of a model: "<category>-<NN>" -> TRUE, FALSE or the bound.
std::map<std::string, std::string> contest_answers(const std::string& model) {
  std::map<std::string, std::string> out;
  for (auto& row : mcc_table("formulas.tsv")) {
    if (row["model"] == model) out[row["category"] + "-" + row["formula"]] = row["answer"];
  }
  return out;
}

/// "<category>-<NN>" of a formula id like `Dekker-PT-010-ReachabilityCardinality-2025-07` (the number is its
/// last two digits); empty when the id names no category.
std::string key_of(const std::string& id) {
  for (const char* category : CATEGORIES) {
    if (id.find(std::string("-") + category + "-") != std::string::npos && id.size() >= 2) {
      return std::string(category) + "-" + id.substr(id.size() - 2);
    }
  }
  return {};
}

/// Whether the model is within this tree's state budget (by answers.tsv); false skips it.
std::uint64_t states_of(const std::string& model) {
  for (auto& row : mcc_table("answers.tsv")) {
    if (row["model"] == model) return std::stoull(row["states"]);
  }
  return 0;
}

/// Runs `analyze --formulas` with the given categories' files of `model` and compares every answer.
void expect_formula_answers(const std::string& model, const std::vector<std::string>& categories,
                            const std::string& extra) {
  const auto answers = contest_answers(model);
  if (answers.empty()) {
    if (under_ci()) FAIL() << "no formula answers of " << model << " under " << mcc_dir();
    GTEST_SKIP() << "no formula answers of " << model << " under " << mcc_dir();
  }
  if (states_of(model) > mcc_state_budget()) GTEST_SKIP() << model << " is checked in the main tree only";
  std::string args = extra;
  for (const auto& c : categories) args += " --formulas \"" + mcc_dir() + "/formulas/" + model + "/" + c + ".xml\"";
  const auto run = run_analyze_json(args + " " + mcc_model_arg(model));
  ASSERT_EQ(run.status, 0) << run.command;
  const auto j = nlohmann::json::parse(run.out);
  ASSERT_TRUE(j.contains("formulas")) << run.command;
  EXPECT_EQ(j["formulas"].size(), 16 * categories.size());
  std::size_t compared = 0;
  for (const auto& f : j["formulas"]) {
    const std::string id = f["id"].get<std::string>();
    const std::string key = key_of(id);
    ASSERT_TRUE(answers.count(key) != 0) << id;
    ASSERT_TRUE(f["answer"].is_string()) << id << " undecided";
    EXPECT_EQ(f["answer"].get<std::string>(), answers.at(key)) << id;
    EXPECT_FALSE(f["techniques"].empty()) << id;
    ++compared;
  }
  EXPECT_EQ(compared, 16 * categories.size());
}

class MccFormulas : public ::testing::TestWithParam<std::string> {};

TEST_P(MccFormulas, EveryFormulaAgreesWithTheContest) {
  expect_formula_answers(GetParam(), {CATEGORIES[0], CATEGORIES[1], CATEGORIES[2]}, "");
}

// Alone, the reachability formulas are decided on the space the stubborn sets reduce (and with --por off on the
// whole of it); the search stops once each is decided.
TEST_P(MccFormulas, ReachabilityFormulasAloneAgreeWithTheContest) {
  expect_formula_answers(GetParam(), {CATEGORIES[0], CATEGORIES[1]}, "");
}

TEST_P(MccFormulas, ReachabilityFormulasWithoutReductionAgreeWithTheContest) {
  expect_formula_answers(GetParam(), {CATEGORIES[0], CATEGORIES[1]}, "--por off");
}

// The structural reduction (implicit places not read by any formula) off: the same answers on the whole net.
TEST_P(MccFormulas, EveryFormulaWithoutStructuralReductionAgreesWithTheContest) {
  expect_formula_answers(GetParam(), {CATEGORIES[0], CATEGORIES[1], CATEGORIES[2]}, "--reduce off");
}

INSTANTIATE_TEST_SUITE_P(Models, MccFormulas, ::testing::ValuesIn(mcc_correctness_models()), mcc_test_name);

TEST(MccFormulaFiles, EveryCorrectnessModelHasItsFormulas) {
  if (!std::filesystem::exists(mcc_dir() + "/formulas.tsv")) GTEST_SKIP() << "MCC suite not found at " << mcc_dir();
  for (const auto& model : mcc_correctness_models()) {
    EXPECT_EQ(contest_answers(model).size(), 48U) << model;
    for (const char* c : CATEGORIES) {
      EXPECT_TRUE(std::filesystem::exists(mcc_dir() + "/formulas/" + model + "/" + c + ".xml")) << model << " " << c;
    }
  }
}

}  // namespace
}  // namespace cellnet::test
