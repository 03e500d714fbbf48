// SPDX-License-Identifier: Apache-2.0
#include "run_outcome.hpp"

#include <array>
#include <utility>

#include "cli.hpp"

namespace cellnet::cli {
namespace {

constexpr std::array<std::pair<runtime::Outcome, int>, 5> CODES{{
    {runtime::Outcome::OK, OK},
    {runtime::Outcome::REFUSED, REFUSED},
    {runtime::Outcome::USAGE, USAGE},
    {runtime::Outcome::FAULT, RUNTIME_FAULT},
    {runtime::Outcome::NO_CELL, NO_CELL},
}};

}  // namespace

int exit_code(runtime::Outcome outcome) {
  for (const auto& [o, code] : CODES) {
    if (o == outcome) return code;
  }
  return RUNTIME_FAULT;
}

runtime::Outcome outcome_of(int exit_code) {
  for (const auto& [o, code] : CODES) {
    if (code == exit_code) return o;
  }
  return runtime::Outcome::FAULT;
}

}  // namespace cellnet::cli
