// SPDX-License-Identifier: Apache-2.0
// A net's two identities, both over base's FNV-1a 64.
#include "cellnet/net/identity.hpp"

#include "cellnet/base/hash.hpp"
#include "cellnet/net/io/yaml_writer.hpp"

namespace cellnet::net {

std::uint64_t content_hash(const Net& net) { return base::fnv1a64(to_yaml(net)); }

std::uint64_t structure_hash(const CompiledNet& net) {
  std::uint64_t hash = base::FNV1A64_OFFSET;
  // Each name is tagged by its kind and closed by a separator, so ("ab", "c") and ("a", "bc") differ.
  auto mix = [&](char kind, const std::string& name) {
    hash = base::fnv1a64(std::string_view(&kind, 1), hash);
    hash = base::fnv1a64(name, hash);
    hash = base::fnv1a64("\xff", hash);
  };
  for (const auto& p : net.place_ids) mix('p', p);
  for (const auto& t : net.transition_ids) mix('t', t);
  for (const auto& s : net.signals) mix('s', s.name);
  return hash;
}

}  // namespace cellnet::net
