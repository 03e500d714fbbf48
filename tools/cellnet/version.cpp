// SPDX-License-Identifier: Apache-2.0
// The only file that includes the generated cellnet_version.hpp, so a new revision recompiles just this one.
#include "version.hpp"

#include "cellnet_version.hpp"

namespace cellnet::cli {

std::string version_text() {
  return std::string("cellnet ") + CELLNET_VERSION + " (git " + CELLNET_GIT_REVISION + ")";
}

}  // namespace cellnet::cli
