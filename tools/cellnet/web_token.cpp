// SPDX-License-Identifier: Apache-2.0
#include "web_token.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <random>

#include "web_static_files.hpp"

namespace cellnet::cli {

bool tokens_equal(std::string_view given, std::string_view expected) {
  // Every byte of the longer one is looked at whatever the contents; a length mismatch is folded in at the end.
  const std::size_t n = std::max(given.size(), expected.size());
  unsigned difference = given.size() == expected.size() ? 0U : 1U;
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = static_cast<unsigned char>(i < given.size() ? given[i] : 0);
    const auto b = static_cast<unsigned char>(i < expected.size() ? expected[i] : 0);
    difference |= static_cast<unsigned>(a ^ b);
  }
  return difference == 0;
}

std::string generate_token() {
  std::array<unsigned char, 16> bytes{};
  std::ifstream urandom("/dev/urandom", std::ios::binary);
  if (!urandom.read(reinterpret_cast<char*>(bytes.data()), bytes.size())) {
    std::random_device device;  // no /dev/urandom (a chroot): the library's source of randomness
    for (auto& b : bytes) b = static_cast<unsigned char>(device());
  }
  static constexpr char digits[] = "0123456789abcdef";
  std::string token;
  for (const unsigned char b : bytes) {
    token.push_back(digits[b >> 4]);
    token.push_back(digits[b & 15]);
  }
  return token;
}

bool is_loopback_address(std::string_view address) {
  return address == "localhost" || address == "::1" || address == "[::1]" || address.starts_with("127.");
}

std::string token_of_request(std::string_view authorization, std::string_view target, std::string_view cookie) {
  constexpr std::string_view bearer = "Bearer ";
  if (authorization.starts_with(bearer)) return std::string(authorization.substr(bearer.size()));
  if (std::string from_query = query_parameter(target, "token"); !from_query.empty()) return from_query;
  constexpr std::string_view name = "cellnet_token=";
  for (std::size_t at = cookie.find(name); at != std::string_view::npos; at = cookie.find(name, at + 1)) {
    if (at != 0 && cookie[at - 1] != ' ' && cookie[at - 1] != ';') continue;
    const std::string_view rest = cookie.substr(at + name.size());
    return std::string(rest.substr(0, rest.find(';')));
  }
  return {};
}

}  // namespace cellnet::cli
