// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Which net this is, by hash. Two identities, each for one question: the content (does this net behave
/// as that one: reload, status, trace) and the structure (do a journal's place, transition and signal numbers
/// still mean the same names: resume).

#include <cstdint>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::net {

/// The content of a flat net: FNV-1a 64 over its YAML form, so formatting and comments do not change it.
std::uint64_t content_hash(const Net& net);

/// The structure a journal's records refer to: FNV-1a 64 over the place, transition and signal names in order.
std::uint64_t structure_hash(const CompiledNet& net);

}  // namespace cellnet::net
