// SPDX-License-Identifier: Apache-2.0
#pragma once
// A net file's `layout:` section written from outside (the live page's "save layout"): the section replaced or
// appended, everything else in the file (comments, order, spacing) left as it was.

#include <map>
#include <string>
#include <string_view>
#include <utility>

namespace cellnet::cli {

/// Where to draw each place or transition, by id as expanded (`m/begin` for a subnet's element).
using LayoutPositions = std::map<std::string, std::pair<double, double>>;

/// `text` (a YAML net file) with its top-level `layout:` section replaced by `positions`, or the section
/// appended when the file has none.
std::string with_layout(std::string_view text, const LayoutPositions& positions);

/// Writes `positions` into the layout section of the net file at `path`: the new text goes to a temporary file
/// beside it, renamed over it, so a reader never sees half a file. "" when done, else what went wrong.
/// @note Blocks on the file system.
std::string save_layout(const std::string& path, const LayoutPositions& positions);

}  // namespace cellnet::cli
