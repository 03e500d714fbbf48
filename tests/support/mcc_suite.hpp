// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Model Checking Contest suite beside the checkout (../shared/mcc, or CELLNET_MCC_DIR): its tables, its
// correctness-tier models, and `cellnet analyze` run on one of them.

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace cellnet::test {

inline std::string mcc_dir() {
  if (const char* env = std::getenv("CELLNET_MCC_DIR")) return env;
  return std::string(CELLNET_SOURCE_DIR) + "/../shared/mcc";
}

inline bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

/// The rows of a tab-separated table of the suite, each as column name -> cell.
inline std::vector<std::map<std::string, std::string>> mcc_table(const std::string& file) {
  std::vector<std::map<std::string, std::string>> rows;
  std::ifstream in(mcc_dir() + "/" + file);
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
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < cells.size() && i < header.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Models above this many states run only in the main tree (the sanitizer tree keeps CI short).
inline std::uint64_t mcc_state_budget() {
#ifdef CELLNET_MCC_MAX_STATES
  return CELLNET_MCC_MAX_STATES;
#else
  return UINT64_MAX;
#endif
}

/// The output and exit status of `cellnet analyze --json --quiet --semantics pt ARGS` (ARGS shell-quoted).
struct AnalyzeRun {
  std::string command;
  std::string out;
  int status = -1;
};

inline AnalyzeRun run_analyze_json(const std::string& args) {
  AnalyzeRun run;
  run.command = std::string("\"") + CELLNET_BINARY_DIR + "/bin/cellnet\" analyze --json --quiet --semantics pt " + args;
  FILE* pipe = popen(run.command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buf[65536];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) run.out.append(buf, n);
  run.status = pclose(pipe);
  return run;
}

/// The PNML file of a model of the suite, quoted for the shell.
inline std::string mcc_model_arg(const std::string& model) {
  return "\"" + mcc_dir() + "/models/" + model + ".pnml\"";
}

// The model list is fixed here, not read from the suite, so that a missing suite shows up as skipped tests
// rather than as no tests at all.
inline const std::vector<std::string>& mcc_correctness_models() {
  static const std::vector<std::string> models = {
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
  return models;
}

/// A model's name as a gtest parameter name.
inline std::string mcc_test_name(const ::testing::TestParamInfo<std::string>& param) {
  std::string name = param.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

}  // namespace cellnet::test
