// SPDX-License-Identifier: Apache-2.0
#pragma once
// The supervisor's LTTng-UST tracepoints (firings, commands, statuses); nothing at all when the build has no
// LTTng (CELLNET_WITH_LTTNG off).

#include <cstdint>
#include <string>

#ifdef CELLNET_WITH_LTTNG
#include "trace/lttng/lttng_calls.h"
#endif

namespace cellnet::runtime::detail {

#ifdef CELLNET_WITH_LTTNG
inline void lttng_fire(const std::string& cell, const std::string& transition, std::uint64_t seq) noexcept {
  cellnet_lttng_fire(cell.c_str(), transition.c_str(), seq);
}
inline void lttng_command(const std::string& cell, const std::string& place, const std::string& device,
                          const std::string& command, std::uint64_t seq) noexcept {
  cellnet_lttng_command(cell.c_str(), place.c_str(), device.c_str(), command.c_str(), seq);
}
inline void lttng_status(const std::string& cell, const std::string& place, std::uint64_t seq, bool done) noexcept {
  cellnet_lttng_status(cell.c_str(), place.c_str(), seq, done ? 1 : 0);
}
#else
inline void lttng_fire(const std::string&, const std::string&, std::uint64_t) noexcept {}
inline void lttng_command(const std::string&, const std::string&, const std::string&, const std::string&,
                          std::uint64_t) noexcept {}
inline void lttng_status(const std::string&, const std::string&, std::uint64_t, bool) noexcept {}
#endif

}  // namespace cellnet::runtime::detail
