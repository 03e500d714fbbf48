// SPDX-License-Identifier: Apache-2.0
#include "state_space/block_filing.hpp"

#include <algorithm>

#include "state_space/store.hpp"

namespace cellnet::analysis::state_space {
namespace {

Sighting sighting(std::size_t slice, std::size_t k) { return std::uint64_t{slice} << 32 | k; }

/// The shard of a successor's hash when `shards` threads file a block (bits the table's slot does not use).
std::size_t shard_of(std::uint64_t h, std::size_t shards) { return (h >> 40) % shards; }

}  // namespace

BlockFiling::BlockFiling(Crew& crew, std::size_t parts, StateSpace& out, bool keep_graph)
    : crew_(crew),
      out_(out),
      keep_graph_(keep_graph),
      slices_(parts),
      ranges_(parts),
      fresh_(parts * parts),
      base_(parts),
      arc_base_(parts),
      seen_(parts) {}

void BlockFiling::sort_by_shard(Slice& slice, std::size_t shards) {
  const Batch& batch = slice.successors;
  slice.by_shard.resize(shards);
  for (auto& list : slice.by_shard) list.clear();
  slice.first.resize(batch.count);
  for (std::size_t k = 0; k < batch.count; ++k) {
    if (slice.known[k] == UINT32_MAX) slice.by_shard[shard_of(batch.hashes[k], shards)].push_back(static_cast<std::uint32_t>(k));
  }
}

bool BlockFiling::file(std::uint64_t limit, bool parents) {
  StateSpace::Store& store = *out_.store_;
  const std::size_t n = slices_.size();
  crew_.run(n, [&](std::size_t w) { find_firsts(w); });
  std::uint64_t fresh = 0;
  std::uint64_t arcs = 0;
  for (std::size_t v = 0; v < n; ++v) {
    base_[v] = store.size() + fresh;
    for (std::size_t w = 0; w < n; ++w) fresh += fresh_[w * n + v];
    arc_base_[v] = out_.edges_ + arcs;
    arcs += slices_[v].successors.count + slices_[v].successors.also_count;
  }
  if (store.size() + fresh > limit) return false;
  const std::uint64_t size = store.size() + fresh;
  if (const auto [slots, id_bits] = store.shape_for(size); slots != store.slots() || id_bits != store.id_bits()) {
    store.begin_refile(slots, id_bits);
    const std::uint64_t stored = store.size();
    crew_.run(n, [&](std::size_t w) { store.refile_part(stored * w / n, stored * (w + 1) / n, true); });
    store.end_refile();
  }
  store.reserve(fresh);
  if (parents) {
    out_.parent_.resize(size);
    out_.parent_transition_.resize(size);
  }
  crew_.run(n, [&](std::size_t v) { place_new(v, parents); });
  store.commit(size);
  if (keep_graph_) {
    out_.edge_begin_.resize(ranges_.back().second);
    out_.edge_target_.resize(out_.edges_ + arcs);
    out_.edge_transition_.resize(out_.edges_ + arcs);
    crew_.run(n, [&](std::size_t v) { record_arcs(v); });
  }
  out_.edges_ += arcs;
  return true;
}

void BlockFiling::cut_after(std::size_t v, std::uint64_t u, std::uint32_t k1, bool keep_parents) {
  const Slice& slice = slices_[v];
  const std::uint64_t base = base_[v];
  std::uint64_t states = base;
  for (std::uint32_t k = k1; k-- > 0;) {
    // The slice numbers its new states in order: the last one before k1 is the last to keep.
    const StateId id = slice.known[k];
    if (id != UINT32_MAX && id >= base) {
      states = std::uint64_t{id} + 1;
      break;
    }
  }
  out_.store_->truncate(states);
  out_.edges_ = arc_base_[v] + k1 + (k1 == 0 ? 0 : slice.successors.also_end[k1 - 1]);
  if (keep_graph_) {
    out_.edge_begin_.resize(u + 1);
    out_.edge_target_.resize(out_.edges_);
    out_.edge_transition_.resize(out_.edges_);
  }
  if (keep_parents) {
    out_.parent_.resize(states);
    out_.parent_transition_.resize(states);
  }
}

const std::uint8_t* BlockFiling::packed(const Slice& slice, std::size_t k) const {
  return slice.successors.bytes.data() + k * out_.store_->stride();
}

void BlockFiling::find_firsts(std::size_t w) {
  const StateSpace::Store& store = *out_.store_;
  const std::size_t n = slices_.size();
  std::size_t wanted = 0;
  for (const Slice& slice : slices_) wanted += slice.by_shard[w].size();
  std::size_t size = 16;
  while (size < 2 * wanted) size *= 2;
  std::vector<Seen>& seen = seen_[w];
  seen.assign(size, Seen{0, 0});
  const std::size_t mask = size - 1;
  for (std::size_t v = 0; v < n; ++v) {
    Slice& slice = slices_[v];
    std::uint64_t fresh = 0;
    for (const std::uint32_t k : slice.by_shard[w]) {
      const std::uint64_t h = slice.successors.hashes[k];
      const std::uint8_t* bytes = packed(slice, k);
      for (std::size_t i = h & mask;; i = (i + 1) & mask) {
        if (seen[i].sighting_1 == 0) {
          seen[i] = {h, sighting(v, k) + 1};
          slice.first[k] = sighting(v, k);
          ++fresh;
          break;
        }
        if (seen[i].hash != h) continue;
        const Sighting other = seen[i].sighting_1 - 1;
        if (store.equal(packed(slices_[other >> 32], other & 0xFFFFFFFFU), bytes)) {
          slice.first[k] = other;
          break;
        }
      }
    }
    fresh_[w * n + v] = fresh;
  }
}

void BlockFiling::place_new(std::size_t v, bool parents) {
  StateSpace::Store& store = *out_.store_;
  Slice& slice = slices_[v];
  const std::uint64_t first_state = ranges_[v].first;
  std::uint64_t next = base_[v];
  const std::size_t count = slice.successors.count;
  // The table slots are prefetched AHEAD successors before they are claimed (each is a cache miss).
  constexpr std::size_t AHEAD = 8;
  for (std::size_t k = 0; k < std::min(AHEAD, count); ++k) store.prefetch(slice.successors.hashes[k]);
  std::size_t i = 0;  // the state of the slice whose successor k is
  for (std::uint32_t k = 0; k < count; ++k) {
    if (k + AHEAD < count) store.prefetch(slice.successors.hashes[k + AHEAD]);
    while (slice.begin[i + 1] <= k) ++i;
    if (slice.known[k] != UINT32_MAX || slice.first[k] != sighting(v, k)) continue;
    const auto id = static_cast<StateId>(next++);
    store.place(id, packed(slice, k), slice.successors.hashes[k]);
    slice.known[k] = id;
    if (parents) {
      out_.parent_[id] = static_cast<StateId>(first_state + i);
      out_.parent_transition_[id] = slice.successors.fired[k];
    }
  }
}

void BlockFiling::record_arcs(std::size_t v) {
  const Slice& slice = slices_[v];
  const Batch& batch = slice.successors;
  const std::uint64_t first_state = ranges_[v].first;
  std::uint64_t e = arc_base_[v];
  for (std::size_t i = 0; i + 1 < slice.begin.size(); ++i) {
    out_.edge_begin_[first_state + i] = e;
    for (std::uint32_t k = slice.begin[i]; k < slice.begin[i + 1]; ++k) {
      StateId target = slice.known[k];
      if (target == UINT32_MAX) {
        const Sighting first = slice.first[k];
        target = slices_[first >> 32].known[first & 0xFFFFFFFFU];
      }
      out_.edge_target_[e] = target;
      out_.edge_transition_[e++] = batch.fired[k];
      for (const net::TransitionId u : batch.also_of(k)) {
        out_.edge_target_[e] = target;
        out_.edge_transition_[e++] = u;
      }
    }
  }
}

}  // namespace cellnet::analysis::state_space
