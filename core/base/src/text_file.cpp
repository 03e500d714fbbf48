// SPDX-License-Identifier: Apache-2.0
#include "cellnet/base/text_file.hpp"

#include <fstream>
#include <sstream>

namespace cellnet::base {

std::optional<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return std::move(buffer).str();
}

}  // namespace cellnet::base
