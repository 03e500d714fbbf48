// SPDX-License-Identifier: Apache-2.0
// The process-wide stop requests of `cellnet run`, and the names of the log levels.
#include "cellnet/runtime/run_options.hpp"

#include <array>
#include <utility>

namespace cellnet::runtime {
namespace {

constexpr std::array<std::pair<LogLevel, const char*>, 5> LEVEL_NAMES{{
    {LogLevel::TRACE, "trace"},
    {LogLevel::DEBUG, "debug"},
    {LogLevel::INFO, "info"},
    {LogLevel::WARN, "warn"},
    {LogLevel::ERROR, "error"},
}};

// At namespace scope, not a function's static: a signal handler may be the first to touch it.
StopRequests g_requests;

}  // namespace

StopRequests& stop_requests() {
  return g_requests;
}

std::optional<LogLevel> parse_log_level(std::string_view name) {
  for (const auto& [level, text] : LEVEL_NAMES) {
    if (name == text) return level;
  }
  return std::nullopt;
}

const char* to_string(LogLevel level) {
  for (const auto& [l, text] : LEVEL_NAMES) {
    if (l == level) return text;
  }
  return "info";
}

}  // namespace cellnet::runtime
