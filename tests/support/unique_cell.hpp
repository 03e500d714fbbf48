// SPDX-License-Identifier: Apache-2.0
#pragma once
// A cell name no other test (or concurrent test run) uses: "t" + pid + a short tag (<= 48 characters).

#include <unistd.h>

#include <string>

namespace cellnet::test {

/// "t<pid>-<tag>", with the tag cut so the name stays within the 48 characters a cell name may have.
inline std::string unique_cell(const std::string& tag) {
  const std::string prefix = "t" + std::to_string(getpid()) + "-";
  return prefix + tag.substr(0, 48 - prefix.size());
}

}  // namespace cellnet::test
