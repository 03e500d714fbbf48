// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The analysis report as JSON (issue 3's keys) and as text for a person.

#include <string>

#include "cellnet/analysis/analysis.hpp"

namespace cellnet::analysis {

/// The report as one JSON object with the keys of issue 3.
std::string to_json(const AnalysisReport& report);

/// The report for a person: one line per property.
std::string to_text(const AnalysisReport& report);

/// Why a search stopped early, for a person ("--time-limit reached", "interrupted", ...).
std::string reason_text(StopReason reason);

}  // namespace cellnet::analysis
