// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The one hash of cellnet: FNV-1a 64, and its text form. Fast, stable across builds and machines, and
/// not cryptographic: it names things (a net, a file), it does not guard them.

#include <cstdint>
#include <string>
#include <string_view>

namespace cellnet::base {

/// FNV-1a 64's starting value (its offset basis).
inline constexpr std::uint64_t FNV1A64_OFFSET = 0xcbf29ce484222325ULL;

/// Folds `bytes` into an FNV-1a 64 hash; pass the previous result as `hash` to hash several pieces as one.
constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash = FNV1A64_OFFSET) noexcept {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

/// A hash as 16 lower-case hex digits.
std::string to_hex(std::uint64_t hash);

}  // namespace cellnet::base
