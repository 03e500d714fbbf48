// SPDX-License-Identifier: Apache-2.0
#pragma once
// Loading the NET argument of a subcommand, printing every problem the way `cellnet check` does.

#include <optional>
#include <string>

#include "cellnet/net/net.hpp"

namespace cellnet::cli {

/// Loads and expands a net; on failure prints FILE:LINE:COL: error: message lines to stderr and returns nullopt.
std::optional<net::Net> load_net_or_report(const std::string& path);

/// Writes `text` to `path`, or to stdout when `path` is empty or "-". False (with a message) on failure.
bool write_output(const std::string& path, const std::string& text);

}  // namespace cellnet::cli
