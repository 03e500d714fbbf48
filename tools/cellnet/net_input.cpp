// SPDX-License-Identifier: Apache-2.0
#include "net_input.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/load.hpp"

namespace cellnet::cli {

std::optional<net::Net> load_net_or_report(const std::string& path) {
  auto result = net::load_net(path);
  if (!result.ok()) {
    std::cerr << base::format_compiler_style(result.diagnostics);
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
    std::cerr << base::format_compiler_style({{path}, std::string("cannot write: ") + std::strerror(errno)}) << "\n";
    return false;
  }
  return true;
}

}  // namespace cellnet::cli
