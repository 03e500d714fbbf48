// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet web`: which file of the page's folder a request names, and the parts of a request target.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cellnet::cli {

/// Percent-decodes a URL path; nullopt on a malformed escape or an encoded NUL.
std::optional<std::string> percent_decode(std::string_view text);

/// The value of query parameter `key` of a request target ("/?token=abc"), percent-decoded; "" when absent.
std::string query_parameter(std::string_view target, std::string_view key);

/// The file of folder `root` that request target `target` names ("/" is index.html), or nullopt when it names
/// nothing there: no such regular file, a `..` or backslash in the decoded path, or a path (a symbolic link
/// included) that leads outside `root`, whatever the URL encodes.
std::optional<std::filesystem::path> resolve_static_file(const std::filesystem::path& root, std::string_view target);

/// The Content-Type of a served file, by its extension (application/octet-stream when unknown).
std::string_view content_type_of(const std::filesystem::path& file);

}  // namespace cellnet::cli
