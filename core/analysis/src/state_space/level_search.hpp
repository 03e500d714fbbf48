// SPDX-License-Identifier: Apache-2.0
#pragma once
// The parallel search where nothing decides state by state what is filed (a bit-set store, no reduction): the
// markings are shared out among the threads by hash, each thread the only one to read and write its share's
// store, and the search goes a breadth-first level at a time, numbering each level's new states as one thread
// numbers them.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "cellnet/analysis/state_space.hpp"
#include "state_space/batch.hpp"
#include "state_space/crew.hpp"

namespace cellnet::analysis::state_space {

/// Which of `parts` threads owns the markings of hash `h`: bits 32 to 39, which neither a store's table slot
/// (the low bits) nor its tag (the top bits, above 26 bits of state number at least) uses.
inline std::size_t owner_of(std::uint64_t h, std::size_t parts) { return (((h >> 32) & 0xFFU) * parts) >> 8; }

/// The share a successor is made for: those whose owner_of is `part` have their table slot prefetched in `own`
/// (none when null).
struct Share {
  const StateSpace::Store* own;
  std::size_t part;
  std::size_t parts;
};

/// What the search asks of the explorer.
struct LevelHooks {
  /// Appends the successors of a marking (packed as the store packs it) to the batch, prefetching the slots of
  /// those of the share; false when one does not fit the marking mode. @note Called on several threads at once.
  std::function<bool(const std::uint8_t*, Batch&, const Share&)> expand;
  /// on_expanded (unset: nobody asks), told of each state in state order with its enabled transitions.
  /// @note Called on the crew's calling thread.
  std::function<bool(StateId, std::span<const net::TransitionId>)> told;
  /// Why the search must stop now (NONE: it goes on; `memory`: also read the resident memory).
  /// @note Called on several threads at once.
  std::function<StopReason(bool memory)> stop_now;
  /// Called after each level. @note Called on the crew's calling thread.
  std::function<void()> progress;
};

/// The partitioned level-by-level search. Each thread owns the markings whose hash falls in its share, in a
/// store of its own (a part of the search's store). Each level runs in four rounds of the crew, one part per
/// thread: (1) each part expands its own states of the level, looks the successors of its share up in its own
/// store (a new one is stored there at once, under the first firing that made it: parent and position), and
/// batches the others' successors for them; (2) each part looks up what it was sent, in the order it was sent,
/// keeping for each new state the lowest first firing, the one a single thread meets first; (3) the level's new
/// states are numbered in the order of their first firings, each part a contiguous range of numbers: the
/// search's store records each number's part and its number there, and its parent; (4) each part takes its
/// numbered states as its next level. Arcs and on_expanded follow in state order on the calling thread, when
/// asked for. Between the threads pass only the batches and a level's first firings, each read after the round
/// that wrote it: no thread reads a cache line while another writes it.
class LevelSearch {
 public:
  enum class Result { EXPLORED, NOT_ONE_SAFE };

  /// A search into `out`, whose store holds the initial state alone, with `crew`'s threads.
  LevelSearch(Crew& crew, StateSpace& out, LevelHooks hooks, bool keep_graph, bool keep_parents);
  ~LevelSearch();
  LevelSearch(const LevelSearch&) = delete;
  LevelSearch& operator=(const LevelSearch&) = delete;

  /// Explores to the end, or until `limit` states are stored, a stop, or an answer (out's stop reason says
  /// which). NOT_ONE_SAFE: a firing put a second token in a place (out is then to be thrown away).
  Result run(std::uint64_t limit);

 private:
  struct Part;

  /// Round 1 for part t.
  void expand_part(std::size_t t);
  /// Round 2 for part t.
  void receive_part(std::size_t t);
  /// Round 3: numbers [first, last) of the level's new states (ranks in first-firing order).
  void number_part(std::uint64_t first, std::uint64_t last);
  /// Round 4 for part t: its first `kept` new states (in rank order), numbered, become its next level.
  void settle_part(std::size_t t);
  /// Runs job(t) for every part: on the crew, or on this thread alone when the level is small.
  void each_part(bool small, const std::function<void(std::size_t)>& job);

  /// Looks a successor up in a part's store (`later`: it was sent by another part); stores it as a new state
  /// of the level when it is not there, lowers a new state's first firing when this one is earlier. Returns
  /// its number in the part's store.
  std::uint64_t look_up(Part& part, const std::uint8_t* bytes, std::uint64_t h, std::uint64_t key,
                        net::TransitionId fired, bool later);
  /// The state number a successor reference of part t resolves to (after round 4).
  [[nodiscard]] StateId resolve(std::size_t t, std::uint64_t ref) const;
  /// The first firing (key) of the new state of rank r in the level (r below the level's new states).
  [[nodiscard]] std::uint64_t key_of_rank(std::uint64_t r) const;
  /// How many of the level's new states have a first firing at most `key`.
  [[nodiscard]] std::uint64_t ranks_up_to(std::uint64_t key) const;

  /// After the level's numbering: records the arcs and tells on_expanded in state order, and stops where one
  /// thread stops (at `cut_key` when the limit cut the level). False when the search stops here.
  bool record_level(std::uint64_t level_begin, std::uint64_t level_end, std::uint64_t cut_key);
  /// The arcs of the level's states [level_begin, level_end) before the firing `cut_key`, made again (the
  /// limit cut the level and no arcs were logged). @note Calling thread.
  std::uint64_t arcs_before(std::uint64_t level_begin, std::uint64_t level_end, std::uint64_t cut_key);
  /// The part whose frontier holds state g, walking the frontiers in state order (`at`: each part's
  /// position).
  [[nodiscard]] std::size_t part_of(StateId g, std::vector<std::size_t>& at) const;

  Crew& crew_;
  StateSpace& out_;
  LevelHooks hooks_;
  bool keep_graph_;
  bool parents_;
  bool record_;                        ///< arcs or on_expanded: the parts log each successor's reference
  std::vector<std::uint8_t> initial_;  ///< the initial marking (the store's own, before its parts hold them)
  std::vector<std::unique_ptr<Part>> parts_;
  std::uint64_t level_end_ = 0;  ///< the first number of the level's new states
  std::atomic<int> stop_{0};     ///< a StopReason a part met in round 1
  std::vector<net::TransitionId> enabled_;
};

}  // namespace cellnet::analysis::state_space
