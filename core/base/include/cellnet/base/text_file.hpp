// SPDX-License-Identifier: Apache-2.0
#pragma once
// Whole-file reading for the readers, so that each says only what it parses and what its file is called.

#include <optional>
#include <string>
#include <string_view>

#include "cellnet/base/diagnostic.hpp"

namespace cellnet::base {

/// The content of the file at `path`, byte for byte, or nullopt when it cannot be opened. Blocks on the read.
std::optional<std::string> read_text_file(const std::string& path);

/// `parse(text, path)` over the content of `path`; a file that cannot be opened gives a default Result whose
/// `diagnostics` say "cannot open the WHAT" at `path`.
template <typename Result, typename Parse>
Result parse_text_file(const std::string& path, std::string_view what, Parse&& parse) {
  std::optional<std::string> text = read_text_file(path);
  if (!text) {
    Result result;
    result.diagnostics.error(SourceLocation{path, 0, 0}, "cannot open the " + std::string(what));
    return result;
  }
  return parse(*text, path);
}

}  // namespace cellnet::base
