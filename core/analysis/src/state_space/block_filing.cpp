// SPDX-License-Identifier: Apache-2.0
#include "state_space/block_filing.hpp"

#include <algorithm>
#include <atomic>

#include "state_space/store.hpp"

namespace cellnet::analysis::state_space {

BlockFiling::BlockFiling(Crew& crew, std::size_t parts, StateSpace& out, bool keep_graph)
    : crew_(crew),
      out_(out),
      keep_graph_(keep_graph),
      slices_(parts),
      ranges_(parts),
      offset_(parts + 1),
      fresh_(parts),
      base_(parts),
      arc_base_(parts) {}

bool BlockFiling::file(std::uint64_t limit, bool parents, const std::function<void(std::size_t)>* beside) {
  StateSpace::Store& store = *out_.store_;
  const std::size_t n = slices_.size();
  std::uint64_t arcs = 0;
  for (std::size_t v = 0; v < n; ++v) {
    Slice& slice = slices_[v];
    const std::size_t count = slice.successors.count;
    offset_[v + 1] = offset_[v] + count;
    arc_base_[v] = out_.edges_ + arcs;
    arcs += count + slice.successors.also_count;
    fresh_[v] = 0;
    // Sized here: in the round, another slice's thread may mark an entry not new.
    slice.known.resize(count);
    slice.slot.resize(count);
  }
  sighting_bytes_.resize(offset_[n]);
  sighting_slice_.resize(offset_[n]);
  const auto room = store.shape_for_sightings(offset_[n]);
  if (room.second == 0) {
    for (Slice& slice : slices_) std::fill(slice.known.begin(), slice.known.end(), NOT_STORED);
    return false;
  }
  if (room != std::pair{store.slots(), store.id_bits()}) grow_table(room);
  crew_.run(n, [&](std::size_t v) { sight_slice(v); });
  std::uint64_t fresh = 0;
  for (std::size_t v = 0; v < n; ++v) {
    base_[v] = store.size() + fresh;
    fresh += fresh_[v];
  }
  if (store.size() + fresh > limit) {
    forget_sightings();
    return false;
  }
  const std::uint64_t size = store.size() + fresh;
  store.reserve(fresh);
  if (parents) {
    out_.parent_.resize(size);
    out_.parent_transition_.resize(size);
  }
  crew_.run(beside == nullptr ? n : 2 * n, [&](std::size_t v) {
    if (v < n) {
      settle_slice(v, parents);
    } else {
      (*beside)(v - n);
    }
  });
  store.commit(size);
  if (keep_graph_) {
    out_.edge_begin_.resize(ranges_.back().second);
    out_.edge_target_.resize(out_.edges_ + arcs);
    out_.edge_transition_.resize(out_.edges_ + arcs);
    crew_.run(n, [&](std::size_t v) { record_arcs(v); });  // before the table grows: it reads the slots
  }
  out_.edges_ += arcs;
  // As find_or_insert would have grown it, so the table is the serial search's.
  if (const auto shape = store.shape_for(size); shape != std::pair{store.slots(), store.id_bits()}) grow_table(shape);
  return true;
}

void BlockFiling::grow_table(std::pair<std::size_t, std::uint32_t> shape) {
  StateSpace::Store& store = *out_.store_;
  const std::size_t n = slices_.size();
  store.begin_refile(shape.first, shape.second);
  const std::uint64_t stored = store.size();
  crew_.run(n, [&](std::size_t w) { store.refile_part(stored * w / n, stored * (w + 1) / n, true); });
  store.end_refile();
}

void BlockFiling::forget_sightings() {
  StateSpace::Store& store = *out_.store_;
  store.truncate(store.size());  // files the stored states again: the sightings go
  for (Slice& slice : slices_) {
    for (StateId& id : slice.known) {
      if (id == NEW_IN_BLOCK) id = NOT_STORED;
    }
  }
}

void BlockFiling::sight_slice(std::size_t v) {
  StateSpace::Store& store = *out_.store_;
  Slice& slice = slices_[v];
  const Batch& batch = slice.successors;
  const std::size_t count = batch.count;
  const std::size_t stride = store.stride();
  const std::uint64_t j0 = offset_[v];
  // Before any of them is sighted: a thread that meets one in the table (acquire) then reads these.
  for (std::size_t k = 0; k < count; ++k) {
    sighting_bytes_[j0 + k] = batch.bytes.data() + k * stride;
    sighting_slice_[j0 + k] = static_cast<std::uint32_t>(v);
  }
  const auto bytes_of = [this](std::uint64_t j) { return sighting_bytes_[j]; };
  // Two stages as in the serial search: a successor's slot is prefetched 2 x AHEAD entries before its lookup,
  // and the marking its slot points at AHEAD entries before (a lookup is short: 8 and 32 measured slower than 16).
  constexpr std::size_t AHEAD = 16;
  for (std::size_t k = 0; k < std::min(2 * AHEAD, count); ++k) store.prefetch(batch.hashes[k]);
  for (std::size_t k = 0; k < std::min(AHEAD, count); ++k) store.prefetch_marking_sighting(batch.hashes[k]);
  std::uint64_t fresh = 0;
  for (std::size_t k = 0; k < count; ++k) {
    if (k + 2 * AHEAD < count) store.prefetch(batch.hashes[k + 2 * AHEAD]);
    if (k + AHEAD < count) store.prefetch_marking_sighting(batch.hashes[k + AHEAD]);
    // Marked new before the slot is claimed: a lower sighting that takes the slot then marks it not new.
    slice.known[k] = NEW_IN_BLOCK;
    const auto seen = store.sight(batch.bytes.data() + k * stride, batch.hashes[k], j0 + k, bytes_of);
    switch (seen.kind) {
      case StateSpace::Store::Sighted::STORED:
        slice.known[k] = seen.state;
        break;
      case StateSpace::Store::Sighted::LATER:
        slice.known[k] = NOT_STORED;
        slice.slot[k] = seen.slot;
        break;
      case StateSpace::Store::Sighted::FIRST:
        slice.slot[k] = seen.slot;
        ++fresh;
        if (seen.displaced != StateSpace::Store::NO_SIGHTING) {
          const std::uint64_t j = seen.displaced;
          const std::size_t w = sighting_slice_[j];
          slices_[w].known[j - offset_[w]] = NOT_STORED;
          std::atomic_ref<std::uint64_t>(fresh_[w]).fetch_sub(1, std::memory_order_relaxed);
        }
        break;
    }
  }
  std::atomic_ref<std::uint64_t>(fresh_[v]).fetch_add(fresh, std::memory_order_relaxed);
}

void BlockFiling::settle_slice(std::size_t v, bool parents) {
  StateSpace::Store& store = *out_.store_;
  Slice& slice = slices_[v];
  const Batch& batch = slice.successors;
  const std::uint64_t first_state = ranges_[v].first;
  std::uint64_t next = base_[v];
  const std::size_t count = batch.count;
  const std::size_t stride = store.stride();
  // The table slots are prefetched AHEAD successors before they are written (each is a cache miss).
  constexpr std::size_t AHEAD = 8;
  for (std::size_t k = 0; k < std::min(AHEAD, count); ++k) store.prefetch(batch.hashes[k]);
  std::size_t i = 0;  // the state of the slice whose successor k is
  for (std::uint32_t k = 0; k < count; ++k) {
    if (k + AHEAD < count) store.prefetch(batch.hashes[k + AHEAD]);
    while (slice.begin[i + 1] <= k) ++i;
    if (slice.known[k] != NEW_IN_BLOCK) continue;
    const auto id = static_cast<StateId>(next++);
    store.settle(slice.slot[k], id, batch.bytes.data() + k * stride, batch.hashes[k]);
    slice.known[k] = id;
    if (parents) {
      out_.parent_[id] = static_cast<StateId>(first_state + i);
      out_.parent_transition_[id] = batch.fired[k];
    }
  }
}

void BlockFiling::record_arcs(std::size_t v) {
  const StateSpace::Store& store = *out_.store_;
  const Slice& slice = slices_[v];
  const Batch& batch = slice.successors;
  const std::uint64_t first_state = ranges_[v].first;
  std::uint64_t e = arc_base_[v];
  for (std::size_t i = 0; i + 1 < slice.begin.size(); ++i) {
    out_.edge_begin_[first_state + i] = e;
    for (std::uint32_t k = slice.begin[i]; k < slice.begin[i + 1]; ++k) {
      // A later sighting's state is the one settled in its slot.
      const StateId target = slice.known[k] == NOT_STORED ? store.settled(slice.slot[k]) : slice.known[k];
      out_.edge_target_[e] = target;
      out_.edge_transition_[e++] = batch.fired[k];
      for (const net::TransitionId u : batch.also_of(k)) {
        out_.edge_target_[e] = target;
        out_.edge_transition_[e++] = u;
      }
    }
  }
}

void BlockFiling::cut_after(std::size_t v, std::uint64_t u, std::uint32_t k1, bool keep_parents) {
  const Slice& slice = slices_[v];
  const std::uint64_t base = base_[v];
  std::uint64_t states = base;
  for (std::uint32_t k = k1; k-- > 0;) {
    // The slice numbers its new states in order: the last one before k1 is the last to keep.
    const StateId id = slice.known[k];
    if (id != NOT_STORED && id >= base) {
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

}  // namespace cellnet::analysis::state_space
