// The correctness tier of ../shared/mcc (issue 3): `cellnet analyze --json --semantics pt` must agree exactly
// with the Model Checking Contest's answers on states, edges, deadlock, live, quasi_live and stable_marking.
// The suite is found through CELLNET_MCC_DIR; missing, it fails under CI=true and is skipped otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

struct Answer {
  std::string model;
  std::map<std::string, std::string> fields;
};

std::string mcc_dir() {
  if (const char* env = std::getenv("CELLNET_MCC_DIR")) return env;
  return std::string(CELLNET_SOURCE_DIR) + "/../shared/mcc";
}

bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

std::vector<Answer> correctness_answers() {
  std::vector<Answer> out;
  std::ifstream in(mcc_dir() + "/answers.tsv");
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    Answer a;
    for (std::size_t i = 0; i < cells.size() && i < header.size(); ++i) a.fields[header[i]] = cells[i];
    a.model = a.fields["model"];
    if (a.fields["tier"] == "correctness") out.push_back(a);
  }
  return out;
}

/// Models above this many states run only in the main tree (the sanitizer tree keeps CI short).
std::uint64_t state_budget() {
#ifdef CELLNET_MCC_MAX_STATES
  return CELLNET_MCC_MAX_STATES;
#else
  return UINT64_MAX;
#endif
}

TEST(MccSuite, IsPresent) {
  const bool present = std::filesystem::exists(mcc_dir() + "/answers.tsv");
  if (!present && under_ci()) FAIL() << "MCC suite not found at " << mcc_dir() << " (set CELLNET_MCC_DIR)";
  if (!present) GTEST_SKIP() << "MCC suite not found at " << mcc_dir() << " (set CELLNET_MCC_DIR)";
  EXPECT_GE(correctness_answers().size(), 50U);
}

class MccCorrectness : public ::testing::TestWithParam<std::string> {};

/// Runs `cellnet analyze --json --quiet --semantics pt EXTRA MODEL` and compares with the contest answers.
void expect_contest_answers(const std::string& model, const std::string& extra) {
  const auto answers = correctness_answers();
  auto it = std::find_if(answers.begin(), answers.end(), [&](const Answer& a) { return a.model == model; });
  if (it == answers.end()) {
    if (under_ci()) FAIL() << "model " << model << " not in " << mcc_dir();
    GTEST_SKIP() << "model " << model << " not found under " << mcc_dir();
  }
  const Answer& a = *it;
  if (std::stoull(a.fields.at("states")) > state_budget()) {
    GTEST_SKIP() << a.model << " has " << a.fields.at("states") << " states; checked in the main tree only";
  }
  const std::string cmd = std::string("\"") + CELLNET_BINARY_DIR + "/bin/cellnet\" analyze --json --quiet --semantics pt " + extra + " \"" +
                          mcc_dir() + "/models/" + a.model + ".pnml\"";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[65536];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  ASSERT_EQ(status, 0) << cmd;
  const auto j = nlohmann::json::parse(out);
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

// The model list is fixed here, not read from the suite, so that a missing suite shows up as skipped tests
// rather than as no tests at all.
const char* const MODELS[] = {
    "AirplaneLD-PT-0010", "Anderson-PT-04", "AutoFlight-PT-01a", "AutoFlight-PT-02a", "AutonomousCar-PT-02a",
    "AutonomousCar-PT-03a", "CircadianClock-PT-000001", "CloudDeployment-PT-2a", "Dekker-PT-010",
    "DrinkVendingMachine-PT-02", "ERK-PT-000001", "EisenbergMcGuire-PT-03", "Eratosthenes-PT-020",
    "FlexibleBarrier-PT-04a", "IBM319-PT-none", "IBM703-PT-none", "LamportFastMutEx-PT-2", "LamportFastMutEx-PT-3",
    "NeoElection-PT-2", "ParamProductionCell-PT-1", "PermAdmissibility-PT-01", "Peterson-PT-2",
    "Philosophers-PT-000010", "PhilosophersDyn-PT-03", "Raft-PT-02", "Railroad-PT-005", "ResAllocation-PT-R002C002",
    "ResAllocation-PT-R003C002", "ResAllocation-PT-R003C005", "ResAllocation-PT-R005C002", "RwMutex-PT-r0010w0010",
    "RwMutex-PT-r0010w0020", "RwMutex-PT-r0010w0100", "RwMutex-PT-r0010w0500", "SharedMemory-PT-000005",
    "ShieldIIPs-PT-001A", "ShieldPPPs-PT-001A", "ShieldPPPt-PT-001A", "ShieldRVs-PT-001B", "ShieldRVs-PT-002A",
    "ShieldRVt-PT-001B", "ShieldRVt-PT-002A", "SimpleLoadBal-PT-02", "SmartHome-PT-01", "StigmergyCommit-PT-03a",
    "StigmergyCommit-PT-04a", "StigmergyElection-PT-03a", "StigmergyElection-PT-04a", "StigmergyElection-PT-06a",
    "Sudoku-PT-AN01", "Sudoku-PT-AN03", "Sudoku-PT-BN01", "TokenRing-PT-010"};

TEST(MccSuite, EveryCorrectnessModelIsListed) {
  const auto answers = correctness_answers();
  if (answers.empty()) GTEST_SKIP() << "MCC suite not found at " << mcc_dir();
  for (const auto& a : answers) {
    EXPECT_NE(std::find(std::begin(MODELS), std::end(MODELS), a.model), std::end(MODELS)) << a.model;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, MccCorrectness,
                         ::testing::ValuesIn(std::vector<std::string>(std::begin(MODELS), std::end(MODELS))),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
