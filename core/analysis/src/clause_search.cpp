// SPDX-License-Identifier: Apache-2.0
// Two watched literals per clause: a clause is looked at only when one of its two watched literals becomes
// false, and backtracking needs no change to the watches (a watched literal that was false becomes unassigned).
#include "clause_search.hpp"

#include <cassert>

namespace cellnet::analysis::detail {
namespace {

constexpr std::int8_t UNSET = -1;

class Search {
 public:
  Search(std::uint32_t variables, const std::vector<std::vector<Literal>>& clauses)
      : clauses_(clauses), value_(variables, UNSET), watches_(2 * static_cast<std::size_t>(variables)) {}

  Satisfiable run(std::uint64_t max_decisions) {
    if (!start()) return Satisfiable::NO;
    std::uint64_t decisions = 0;
    std::uint32_t next = 0;  // every variable below is assigned
    for (;;) {
      if (!propagate()) {
        if (!backtrack()) return Satisfiable::NO;
        if (++decisions > max_decisions) return Satisfiable::UNKNOWN;
        next = 0;
        continue;
      }
      while (next < value_.size() && value_[next] != UNSET) ++next;
      if (next == value_.size()) return Satisfiable::YES;
      if (++decisions > max_decisions) return Satisfiable::UNKNOWN;
      levels_.push_back({negative(next), trail_.size(), false});
      assign(negative(next));
    }
  }

 private:
  struct Level {
    Literal decision;
    std::size_t trail_size;  // before the decision
    bool flipped;            // its other branch is being tried
  };

  [[nodiscard]] bool is_true(Literal l) const { return value_[l / 2] == ((l & 1U) == 0 ? 1 : 0); }
  [[nodiscard]] bool is_false(Literal l) const { return value_[l / 2] == ((l & 1U) == 0 ? 0 : 1); }

  void assign(Literal l) {
    value_[l / 2] = (l & 1U) == 0 ? 1 : 0;
    trail_.push_back(l);
  }

  /// Sets up the watches and assigns the unit clauses; false when a clause is empty or two units clash.
  bool start() {
    working_.reserve(clauses_.size());
    for (const auto& c : clauses_) {
      if (c.empty()) return false;
      working_.push_back(c);
      if (c.size() == 1) {
        if (is_false(c[0])) return false;
        if (!is_true(c[0])) assign(c[0]);
        continue;
      }
      const auto index = static_cast<std::uint32_t>(working_.size() - 1);
      watches_[c[0]].push_back(index);
      watches_[c[1]].push_back(index);
    }
    base_ = trail_.size();
    return true;
  }

  /// Unit propagation from the trail's unread literals; false on a conflict.
  bool propagate() {
    while (head_ < trail_.size()) {
      const Literal falsified = trail_[head_++] ^ 1U;
      auto& watching = watches_[falsified];
      for (std::size_t i = 0; i < watching.size();) {
        auto& c = working_[watching[i]];
        if (c[0] == falsified) std::swap(c[0], c[1]);
        assert(c[1] == falsified);
        if (is_true(c[0])) {
          ++i;
          continue;
        }
        bool moved = false;
        for (std::size_t k = 2; k < c.size() && !moved; ++k) {
          if (is_false(c[k])) continue;
          std::swap(c[1], c[k]);
          watches_[c[1]].push_back(watching[i]);
          watching[i] = watching.back();
          watching.pop_back();
          moved = true;
        }
        if (moved) continue;
        if (is_false(c[0])) return false;
        assign(c[0]);
        ++i;
      }
    }
    return true;
  }

  /// Undoes the latest decision whose other branch is untried and tries it; false when none is left.
  bool backtrack() {
    while (!levels_.empty() && levels_.back().flipped) {
      undo_to(levels_.back().trail_size);
      levels_.pop_back();
    }
    if (levels_.empty()) return false;
    Level& level = levels_.back();
    undo_to(level.trail_size);
    level.flipped = true;
    level.decision ^= 1U;
    assign(level.decision);
    return true;
  }

  void undo_to(std::size_t size) {
    assert(size >= base_);
    while (trail_.size() > size) {
      value_[trail_.back() / 2] = UNSET;
      trail_.pop_back();
    }
    head_ = size;
  }

  const std::vector<std::vector<Literal>>& clauses_;
  std::vector<std::vector<Literal>> working_;  // the clauses, their watched literals first
  std::vector<std::int8_t> value_;
  std::vector<std::vector<std::uint32_t>> watches_;  // per literal: the clauses watching it
  std::vector<Literal> trail_;
  std::vector<Level> levels_;
  std::size_t head_ = 0;
  std::size_t base_ = 0;  // the unit clauses' assignments, never undone
};

}  // namespace

Satisfiable satisfiable(std::uint32_t variables, const std::vector<std::vector<Literal>>& clauses,
                        std::uint64_t max_decisions) {
  return Search(variables, clauses).run(max_decisions);
}

}  // namespace cellnet::analysis::detail
