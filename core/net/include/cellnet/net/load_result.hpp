// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A net read from a file, with everything wrong with the input.

#include <optional>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::net {

/// A net, when one could be made, and everything wrong with the input.
struct LoadResult {
  std::optional<Net> net;
  base::Diagnostics diagnostics;
  /// True when a net was made and no problem was found.
  [[nodiscard]] bool ok() const { return net.has_value() && diagnostics.ok(); }
};

}  // namespace cellnet::net
