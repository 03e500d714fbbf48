// SPDX-License-Identifier: Apache-2.0
#pragma once
// Loading the `cellnet` LTTng-UST tracepoint provider (libcellnet_lttng_provider.so) into a process that runs a
// cell, so that no other command pays for LTTng-UST's start-up.

namespace cellnet::runtime::detail {

/// Loads the provider from this program's plugin directories, once per process (later calls return the first
/// answer); false when the build has no LTTng or the library cannot be loaded, and the tracepoints then stay off.
/// @note Any thread; the first call blocks while LTTng-UST registers with a running session daemon.
bool load_lttng_provider() noexcept;

}  // namespace cellnet::runtime::detail
