// SPDX-License-Identifier: Apache-2.0
#pragma once
// The text of a failed system call, for ipc's error messages.

#include <cstring>
#include <string>

namespace cellnet::ipc::detail {

/// "what: <strerror(error)>".
inline std::string errno_text(const std::string& what, int error) { return what + ": " + std::strerror(error); }

}  // namespace cellnet::ipc::detail
