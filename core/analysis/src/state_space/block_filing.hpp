// SPDX-License-Identifier: Apache-2.0
#pragma once
// Filing a block of expanded states with every thread of the parallel search, numbered as one thread numbers
// them (breadth-first order, the successors of a state in transition order).

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "state_space/batch.hpp"
#include "state_space/crew.hpp"

namespace cellnet::analysis::state_space {

/// Where a successor was made in a block: slice << 32 | its index in that slice.
using Sighting = std::uint64_t;

/// The slices of one block and what the threads share while they file it: per slice (and shard) what is new.
/// There are as many shards as slices. @note file() and cut_after() are called from the crew's calling thread.
class BlockFiling {
 public:
  /// Files blocks of `parts` slices into `out` with `crew`'s threads (`keep_graph`: arcs are recorded too).
  BlockFiling(Crew& crew, std::size_t parts, StateSpace& out, bool keep_graph);

  /// The slices of the block, filled by the explorer before file().
  [[nodiscard]] std::vector<Slice>& slices() { return slices_; }
  [[nodiscard]] const std::vector<Slice>& slices() const { return slices_; }
  /// Per slice: its states [first, last).
  [[nodiscard]] std::vector<std::pair<std::uint64_t, std::uint64_t>>& ranges() { return ranges_; }
  [[nodiscard]] const std::vector<std::pair<std::uint64_t, std::uint64_t>>& ranges() const { return ranges_; }

  /// Sorts a slice's successors not known to the store by the shard of their hash (`shards` slices filing).
  static void sort_by_shard(Slice& slice, std::size_t shards);

  /// Files the successors of the block's expanded slices with every thread, numbered as the serial loop would
  /// number them: per shard of the hashes, where the block first made each new marking (find_firsts); the new
  /// states of each slice are counted, so each slice knows its first number; then per slice, its new states are
  /// stored (place_new) and its arcs recorded (record_arcs). False (and the store untouched) when the block would
  /// pass the state limit: then the serial merge finds where it stops.
  bool file(std::uint64_t limit, bool parents);

  /// After file(): drops the states and arcs the block filed after state u of slice v, whose successors end at
  /// entry k1 of that slice (`keep_parents`: the parents are cut too).
  void cut_after(std::size_t v, std::uint64_t u, std::uint32_t k1, bool keep_parents);

 private:
  /// A slot of a shard's table of first sightings: the marking's hash and its sighting + 1 (0: a free slot).
  struct Seen {
    std::uint64_t hash;
    Sighting sighting_1;
  };

  /// For each successor of shard w not known to the store, in block order: where the block first made its
  /// marking; counts the slices' new states of the shard. @note Runs on several threads at once, each its own
  /// shard: it writes only `first` entries of its shard and its own counts.
  void find_firsts(std::size_t w);
  /// Stores the new states slice v first made, numbered from its base in its order, with their parents.
  /// @note Runs on several threads at once, each its own slice (the store's place() is safe so).
  void place_new(std::size_t v, bool parents);
  /// Writes the arcs of slice v's states from its arc base (every new state numbered by now).
  /// @note Runs on several threads at once, each its own slice.
  void record_arcs(std::size_t v);
  /// Successor k of a slice's batch, packed.
  [[nodiscard]] const std::uint8_t* packed(const Slice& slice, std::size_t k) const;

  Crew& crew_;
  StateSpace& out_;
  bool keep_graph_;
  std::vector<Slice> slices_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges_;
  std::vector<std::uint64_t> fresh_;     // [shard * n + slice]: the new states of the slice that the shard holds
  std::vector<std::uint64_t> base_;      // per slice: the number its first new state gets
  std::vector<std::uint64_t> arc_base_;  // per slice: the index of its first arc
  std::vector<std::vector<Seen>> seen_;  // per shard: an open-addressing table of first sightings
};

}  // namespace cellnet::analysis::state_space
