// SPDX-License-Identifier: Apache-2.0
// Stubborn sets for place/transition nets with read arcs. A set S is stubborn in a marking M when
//  (1) an enabled t in S brings every transition that consumes or reads a place t consumes, and every one that
//      consumes a place t reads: no transition outside S can disable t, nor be disabled by it, so t commutes with
//      any sequence of transitions outside S;
//  (2) a disabled t in S brings every producer of one place that holds it back (its scapegoat): nothing outside
//      S can enable t.
// With at least one enabled transition (a seed) S keeps every dead marking (Valmari). When S also holds the
// transitions that any path to a goal marking must fire (the goal's "interesting" transitions: a comparison
// needs a sum raised or lowered, `enabled(t)` a scapegoat filled, its negation an input drained), every goal that
// is reachable stays reachable, and a set with no enabled transition proves that none is.
#include "cellnet/analysis/stubborn_set.hpp"

#include <algorithm>

namespace cellnet::analysis {
namespace {

/// The comparison that holds exactly when `c` does not.
net::Condition::Compare opposite(net::Condition::Compare c) {
  using C = net::Condition::Compare;
  switch (c) {
    case C::LT: return C::GE;
    case C::LE: return C::GT;
    case C::EQ: return C::NE;
    case C::NE: return C::EQ;
    case C::GE: return C::LT;
    case C::GT: return C::LE;
  }
  return C::EQ;
}

}  // namespace

bool StubbornSets::applies_to(const net::CompiledNet& net) {
  if (net.semantics != net::Semantics::PT) return false;
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto* gates : {&net.permissive[t], &net.inhibitive[t]}) {
      for (const auto& g : *gates) {
        if (g.kind == net::GateKind::PLACE) return false;
      }
    }
  }
  return true;
}

StubbornSets::StubbornSets(const net::CompiledNet& net)
    : net_(net),
      producers_(net.place_count()),
      users_(net.place_count()),
      member_(net.transition_count(), 0),
      enabled_mark_(net.transition_count(), 0) {
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto& a : net.outputs[t]) producers_[a.place].push_back(t);
    for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) users_[a.place].push_back(t);
    }
  }
  cluster_.assign(net.transition_count(), 0);
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    for (const auto& a : net.inputs[t]) cluster_[t] += users_[a.place].size();
    for (const auto& a : net.reads[t]) cluster_[t] += net.place_consumers[a.place].size();
  }
}

void StubbornSets::add(net::TransitionId t) {
  if (member_[t] == stamp_) return;
  member_[t] = stamp_;
  members_.push_back(t);
  work_.push_back(t);
  if (is_enabled(t)) ++enabled_members_;
}

void StubbornSets::add_changing(const net::TokenSum& sum, bool raise) {
  for (const auto& p : sum.places) {
    for (const net::TransitionId t : raise ? producers_[p.id] : net_.place_consumers[p.id]) add(t);
  }
}

void StubbornSets::add_enabling(net::TransitionId t, const std::uint32_t* marking) {
  // The producers of the scapegoat with the fewest of them; none when nothing is short (a fixed gate holds t).
  const std::vector<net::TransitionId>* best = nullptr;
  for (const auto* arcs : {&net_.inputs[t], &net_.reads[t]}) {
    for (const auto& a : *arcs) {
      if (marking[a.place] >= a.weight) continue;
      if (best == nullptr || producers_[a.place].size() < best->size()) best = &producers_[a.place];
    }
  }
  if (best == nullptr) return;
  for (const net::TransitionId u : *best) add(u);
}

void StubbornSets::add_disabling(net::TransitionId t) {
  for (const auto* arcs : {&net_.inputs[t], &net_.reads[t]}) {
    for (const auto& a : *arcs) {
      for (const net::TransitionId u : net_.place_consumers[a.place]) add(u);
    }
  }
}

void StubbornSets::interesting(const net::Condition& c, bool negated, const std::uint32_t* marking) {
  using Op = net::Condition::Op;
  const auto enabled = [&](net::TransitionId t) { return is_enabled(t); };
  if (net::evaluate(c, marking, enabled) != negated) return;  // the goal holds here
  switch (c.op) {
    case Op::TRUE:
    case Op::FALSE:
      return;  // the goal is `false`: no path reaches it
    case Op::NOT:
      interesting(c.operands.front(), !negated, marking);
      return;
    case Op::AND:
    case Op::OR:
      // The goal is a conjunction when AND is not negated or OR is: one false part must change; a disjunction,
      // all of its (false) parts may.
      if ((c.op == Op::AND) != negated) {
        for (const auto& o : c.operands) {
          if (net::evaluate(o, marking, enabled) == negated) {
            interesting(o, negated, marking);
            return;
          }
        }
      } else {
        for (const auto& o : c.operands) interesting(o, negated, marking);
      }
      return;
    case Op::ENABLED:
      if (!negated) {
        for (const auto& t : c.transitions) add_enabling(static_cast<net::TransitionId>(t.id), marking);
      } else {
        for (const auto& t : c.transitions) {
          if (is_enabled(static_cast<net::TransitionId>(t.id))) {
            add_disabling(static_cast<net::TransitionId>(t.id));
            return;  // every enabled one must be disabled: this one will do
          }
        }
      }
      return;
    case Op::COMPARE: {
      const std::int64_t left = net::evaluate(c.left, marking);
      const std::int64_t right = net::evaluate(c.right, marking);
      if (left == right) {
        // Only `!=`, `<` and `>` are false on equal sides: `<` needs the difference lowered, `>` raised, `!=`
        // either.
        const net::Condition::Compare goal = negated ? opposite(c.compare) : c.compare;
        if (goal != net::Condition::Compare::LT) {
          add_changing(c.left, true);
          add_changing(c.right, false);
        }
        if (goal != net::Condition::Compare::GT) {
          add_changing(c.left, false);
          add_changing(c.right, true);
        }
        return;
      }
      // Unequal sides and a false goal: the sides must come closer (or cross), so raise the lower or lower the
      // higher one.
      const bool left_low = left < right;
      add_changing(c.left, left_low);
      add_changing(c.right, !left_low);
      return;
    }
  }
}

bool StubbornSets::close(const std::uint32_t* marking, std::size_t cap) {
  while (!work_.empty()) {
    // A set with `cap` enabled members is no better than one already known: the rest of its closure is waste.
    if (enabled_members_ >= cap) return false;
    ++steps_;
    const net::TransitionId t = work_.back();
    work_.pop_back();
    if (!is_enabled(t)) {
      add_enabling(t, marking);
      continue;
    }
    for (const auto& a : net_.inputs[t]) {
      for (const net::TransitionId u : users_[a.place]) add(u);
    }
    for (const auto& a : net_.reads[t]) {
      for (const net::TransitionId u : net_.place_consumers[a.place]) add(u);
    }
  }
  return enabled_members_ < cap;
}

void StubbornSets::pick_seeds(std::span<const net::TransitionId> enabled) {
  // The MAX_SEEDS enabled transitions with the smallest conflict clusters, smallest first (insertion into a
  // short sorted list).
  seeds_.clear();
  for (const net::TransitionId t : enabled) {
    if (seeds_.size() == MAX_SEEDS && cluster_[t] >= cluster_[seeds_.back()]) continue;
    if (seeds_.size() == MAX_SEEDS) seeds_.pop_back();
    auto at = seeds_.end();
    while (at != seeds_.begin() && cluster_[*(at - 1)] > cluster_[t]) --at;
    seeds_.insert(at, t);
  }
}

void StubbornSets::start() {
  if (++stamp_ == 0) {
    // The stamp wrapped: forget every old mark.
    std::fill(member_.begin(), member_.end(), 0);
    stamp_ = 1;
  }
  members_.clear();
  work_.clear();
  enabled_members_ = 0;
}

void StubbornSets::choose(const std::uint32_t* marking, std::span<const net::TransitionId> enabled,
                          std::span<const Goal> goals, bool deadlocks, std::vector<char>& fire) {
  fire.assign(net_.transition_count(), 0);
  if (enabled.empty()) return;
  if (given_up_) {
    // Every enabled transition is a stubborn set too: the reduction goes on being sound, only without cost.
    for (const net::TransitionId t : enabled) fire[t] = 1;
    return;
  }
  if (++enabled_stamp_ == 0) {
    std::fill(enabled_mark_.begin(), enabled_mark_.end(), 0);
    enabled_stamp_ = 1;
  }
  for (const net::TransitionId t : enabled) enabled_mark_[t] = enabled_stamp_;
  const auto fire_all = [&] {
    for (const net::TransitionId t : enabled) fire[t] = 1;
    weigh(enabled.size(), enabled.size());
  };
  start();
  for (const Goal& g : goals) interesting(*g.condition, g.negated, marking);
  if (!deadlocks || enabled_members_ > 0 || !members_.empty()) {
    if (deadlocks && enabled_members_ == 0) add(enabled.front());
    // A closure that reaches every enabled transition is the plain expansion: stop there.
    if (!close(marking, enabled.size())) return fire_all();
  } else {
    // Deadlocks alone: the seed decides the set's size, so try a few and keep the set with the fewest enabled
    // transitions (each is a successor stored). A seed's closure stops once it is no better than the best.
    if (enabled.size() == 1) return fire_all();  // the only seed: its set fires it
    std::size_t best_enabled = enabled.size();
    pick_seeds(enabled);
    for (std::size_t i = 0; i < seeds_.size() && best_enabled > 1; ++i) {
      start();
      add(seeds_[i]);
      if (!close(marking, best_enabled)) continue;
      best_enabled = enabled_members_;
      best_ = members_;
    }
    if (best_enabled == enabled.size()) return fire_all();
    members_.swap(best_);
  }
  std::size_t fired = 0;
  for (const net::TransitionId t : members_) {
    if (is_enabled(t)) {
      fire[t] = 1;
      ++fired;
    }
  }
  weigh(enabled.size(), fired);
}

void StubbornSets::weigh(std::size_t enabled, std::size_t fired) {
  enabled_seen_ += enabled;
  fired_seen_ += fired;
  if (++chosen_ != TRIAL_STATES) return;
  // Sets that keep nine successors in ten save little and cost a closure per state (many goals at once make
  // such sets): then every enabled transition is fired from here on.
  given_up_ = fired_seen_ * 10 > enabled_seen_ * 9;
}

}  // namespace cellnet::analysis
