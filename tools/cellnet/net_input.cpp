// SPDX-License-Identifier: Apache-2.0
#include "net_input.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>

#include "cellnet/net/load.hpp"

namespace cellnet::cli {

std::optional<net::Net> load_net_or_report(const std::string& path) {
  auto result = net::load_net(path);
  if (!result.ok()) {
    std::cerr << result.diagnostics.to_string();
    return std::nullopt;
  }
  return std::move(*result.net);
}

bool write_output(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    return static_cast<bool>(std::cout);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out << text;
  if (!out) {
    std::cerr << path << ": cannot write: " << std::strerror(errno) << "\n";
    return false;
  }
  return true;
}

}  // namespace cellnet::cli
