// SPDX-License-Identifier: Apache-2.0
#pragma once
// Filing a block of expanded states with every thread of the parallel search, numbered as one thread numbers
// them (breadth-first order, the successors of a state in transition order).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "state_space/batch.hpp"
#include "state_space/crew.hpp"

namespace cellnet::analysis::state_space {

/// The slices of one block and what the threads share while they file it. @note file() and cut_after() are
/// called from the crew's calling thread.
class BlockFiling {
 public:
  /// Files blocks of `parts` slices into `out` with `crew`'s threads (`keep_graph`: arcs are recorded too).
  BlockFiling(Crew& crew, std::size_t parts, StateSpace& out, bool keep_graph);

  /// The slices of the block, expanded by the explorer (without looking their successors up) before file().
  [[nodiscard]] std::vector<Slice>& slices() { return slices_; }
  [[nodiscard]] const std::vector<Slice>& slices() const { return slices_; }
  /// Per slice: its states [first, last).
  [[nodiscard]] std::vector<std::pair<std::uint64_t, std::uint64_t>>& ranges() { return ranges_; }
  [[nodiscard]] const std::vector<std::pair<std::uint64_t, std::uint64_t>>& ranges() const { return ranges_; }

  /// Files the successors of the block's expanded slices with every thread, numbered as the serial loop would
  /// number them: (1) each slice looks its successors up and sights those not stored into the table, where of
  /// equal markings the one made first in the block keeps the slot (sight_slice); (2) each slice's new states
  /// are counted, so it knows its first number; (3) each slice stores its new states in their slots (settle)
  /// and records its arcs (record_arcs); (4) the table grows if it must. False when the block would pass the
  /// state limit (or 32-bit numbers): then the store is as before, every slice's `known` says what was stored,
  /// and the serial merge finds where the search stops. `beside` (unless null): a job of as many parts as the
  /// block has slices, run in step (3)'s round when the block is filed (it may only read stored markings).
  bool file(std::uint64_t limit, bool parents, const std::function<void(std::size_t)>* beside = nullptr);

  /// After file(): drops the states and arcs the block filed after state u of slice v, whose successors end at
  /// entry k1 of that slice (`keep_parents`: the parents are cut too).
  void cut_after(std::size_t v, std::uint64_t u, std::uint32_t k1, bool keep_parents);

 private:
  /// Looks up and sights the successors of slice v. @note Runs on several threads at once, each its own slice;
  /// it marks a sighting of another slice that it takes the slot from as not new.
  void sight_slice(std::size_t v);
  /// Stores the new states of slice v, numbered from its base in its order, with their parents.
  /// @note Runs on several threads at once, each its own slice.
  void settle_slice(std::size_t v, bool parents);
  /// Writes the arcs of slice v's states from its arc base (every new state numbered by now).
  /// @note Runs on several threads at once, each its own slice.
  void record_arcs(std::size_t v);
  /// Forgets the sightings (the table filed again from the stored states): every successor not stored is
  /// unknown again.
  void forget_sightings();
  /// Grows the store's table to {slots, id_bits} with every thread.
  void grow_table(std::pair<std::size_t, std::uint32_t> shape);

  Crew& crew_;
  StateSpace& out_;
  bool keep_graph_;
  std::vector<Slice> slices_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges_;
  std::vector<std::uint64_t> offset_;    // per slice (and one past): the block index of its first successor
  std::vector<std::uint64_t> fresh_;     // per slice: its new states (counted by several threads at once)
  std::vector<std::uint64_t> base_;      // per slice: the number its first new state gets
  std::vector<std::uint64_t> arc_base_;  // per slice: the index of its first arc
  // Per sighting j of the block, written by its slice before it sights (a table lookup that meets sighting j
  // reads them: no search over the slices on the hot path): its marking, and its slice.
  std::vector<const std::uint8_t*> sighting_bytes_;
  std::vector<std::uint32_t> sighting_slice_;
};

}  // namespace cellnet::analysis::state_space
