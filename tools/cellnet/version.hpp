// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file What `cellnet --version` prints: the project version and the git revision the build was configured from.

#include <string>

namespace cellnet::cli {

/// `cellnet VERSION (git REVISION)`; REVISION is `unknown` when the tree was built without git.
std::string version_text();

}  // namespace cellnet::cli
