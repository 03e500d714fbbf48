// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Diagnostics in the form compilers print them, which editors' problem matchers (VS Code's $gcc, Emacs'
/// compilation mode, Vim's quickfix) already read: `FILE:LINE:COL: error: message`.

#include <string>

#include "cellnet/base/diagnostic.hpp"

namespace cellnet::base {

/// How bad a diagnostic is: an error refuses the input, a warning lets it through.
enum class Severity { ERROR, WARNING };

/// "error" or "warning", as compilers spell them.
const char* to_string(Severity severity);

/// `FILE:LINE:COL: error: message` (`warning:` for a warning); the line and column are left out when unknown,
/// as format() leaves them out.
std::string format_compiler_style(const Diagnostic& diagnostic, Severity severity = Severity::ERROR);

/// Every diagnostic of a list in that form, one per line, each ending in a newline: what every command prints
/// for a file it refuses.
std::string format_compiler_style(const Diagnostics& diagnostics, Severity severity = Severity::ERROR);

}  // namespace cellnet::base
