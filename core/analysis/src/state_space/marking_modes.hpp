// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two marking representations the explorer is specialised for: 1-safe markings as bit sets (BitMode<W>,
// word operations on precomputed masks) and k-bounded markings as 32-bit counts (CountMode). Both give the
// successor computation the same shape: load, store, for_each_marked, and a Kernel with each_enabled, fire and
// hash_delta.
//
// Both decide enabledness by the one rule of net/enabling.hpp. CountMode calls it; BitMode is its
// specialisation to the nets bit_store_possible admits (every weight 1, every capacity 1 under ce and none
// under pt, no place both consumed and produced, signal gates free): an input, read or permissive place gate
// needs its bit, an output under ce and an inhibitive place gate forbid theirs. tests/analysis checks that the
// two agree on every reachable state of the paper nets and the MCC correctness models.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/enabling.hpp"
#include "state_space/store.hpp"

namespace cellnet::analysis::state_space {
// Only explorer.cpp includes this header. The anonymous namespace gives the modes, and with them every
// Explorer<Mode>, internal linkage, as when they were one file: GCC then inlines the search loop into run()
// the same way. With external linkage it kept file() and more out of line, and the explorer ran 1.5 to 2
// times slower on the benchmark models.
namespace {

/// No transition (yet): a group without an enabled member, a gap in a table.
inline constexpr net::TransitionId NONE = UINT32_MAX;

/// The bit store handles nets up to 4096 places.
inline constexpr std::size_t MAX_WORDS = 64;

/// 1-safe markings as bit sets; enabledness and firing are word operations on precomputed masks.
/// W > 0 fixes the number of 64-bit words at compile time (nets up to 256 places, the common case), so
/// the word loops unroll and the enabled test runs without branches; W = 0 takes it from the net.
template <std::uint32_t W>
class BitMode {
 public:
  static constexpr bool NEEDS_PARENTS = false;
  static constexpr bool INCREMENTAL_HASH = true;
  struct Marking {
    std::uint64_t w[W == 0 ? MAX_WORDS : W];
  };

  explicit BitMode(const net::CompiledNet& net)
      : words_(static_cast<std::uint32_t>(std::max<std::size_t>((net.place_count() + 63) / 64, 1))),
        stride_(static_cast<std::uint32_t>((net.place_count() + 7) / 8)),
        last_word_(stride_ % 8 == 0 ? (stride_ == 0 ? 0 : ~std::uint64_t{0})
                                    : (std::uint64_t{1} << (8 * (stride_ % 8))) - 1),
        initial_(net.initial) {
    const std::size_t nt = net.transition_count();
    // need and forbid of one transition side by side: one cache line holds everything its test reads.
    test_.assign(nt * 2 * words_, 0);
    clear_.assign(nt * words_, ~std::uint64_t{0});
    set_.assign(nt * words_, 0);
    overflow_check_ = net.semantics == net::Semantics::PT;
    std::uint64_t seed = 0x243F6A8885A308D3ULL;
    keys_.resize(std::size_t{std::max<std::uint32_t>(stride_, 1)} * 8);  // never empty: the store hashes with it
    for (auto& k : keys_) {
      seed += 0x9E3779B97F4A7C15ULL;  // splitmix64
      k = mix(seed);
    }
    delta_.assign(nt, 0);
    for (std::size_t t = 0; t < nt; ++t) {
      // A firing clears its inputs (marked) and sets its outputs (empty, or the bit store is abandoned).
      for (const auto& a : net.inputs[t]) delta_[t] ^= keys_[a.place];
      for (const auto& a : net.outputs[t]) delta_[t] ^= keys_[a.place];
    }
    auto bit = [](std::vector<std::uint64_t>& v, std::size_t t, std::uint32_t words, net::PlaceId p, bool on) {
      if (on) {
        v[t * words + p / 64] |= std::uint64_t{1} << (p % 64);
      } else {
        v[t * words + p / 64] &= ~(std::uint64_t{1} << (p % 64));
      }
    };
    for (std::size_t t = 0; t < nt; ++t) {
      auto need = [&](net::PlaceId p) { bit(test_, 2 * t, words_, p, true); };
      auto forbid = [&](net::PlaceId p) { bit(test_, 2 * t + 1, words_, p, true); };
      for (const auto& a : net.inputs[t]) {
        need(a.place);
        bit(clear_, t, words_, a.place, false);
      }
      for (const auto& a : net.reads[t]) need(a.place);
      for (const auto& a : net.outputs[t]) {
        bit(set_, t, words_, a.place, true);
        // ce: an output that is not also an input must be empty (paper eq. 1).
        if (net.semantics == net::Semantics::CE) forbid(a.place);
      }
      for (const auto& g : net.permissive[t]) {
        if (g.kind == net::GateKind::PLACE) need(g.index);
      }
      for (const auto& g : net.inhibitive[t]) {
        if (g.kind == net::GateKind::PLACE) forbid(g.index);
      }
    }
  }

  [[nodiscard]] std::uint32_t stride() const { return stride_; }
  [[nodiscard]] std::vector<std::uint64_t> zobrist_keys() const { return keys_; }
  /// Per group of transitions, the places all of its members need marked and need empty, and, when each member
  /// needs just one place more and no two the same (a guard unfolded per value it reads), which member that
  /// place enables: the marked ones among those places then name the enabled members without testing each.
  void use_groups(const std::vector<std::uint32_t>& member_begin, const std::vector<net::TransitionId>& members) {
    const std::size_t groups = member_begin.size() - 1;
    const std::size_t span = 2 * std::size_t{words_};
    group_test_.assign(groups * span, ~std::uint64_t{0});
    pick_mask_.assign(groups * words_, 0);
    pick_low_.assign(groups, 0);
    pick_offset_.assign(groups, NO_PICK);
    for (std::size_t g = 0; g < groups; ++g) {
      std::uint64_t* common = group_test_.data() + g * span;
      for (std::uint32_t i = member_begin[g]; i < member_begin[g + 1]; ++i) {
        for (std::size_t k = 0; k < span; ++k) common[k] &= test_[std::size_t{members[i]} * span + k];
      }
      if (member_begin[g + 1] - member_begin[g] < 2) continue;
      std::vector<std::pair<net::PlaceId, net::TransitionId>> picked;
      for (std::uint32_t i = member_begin[g]; i < member_begin[g + 1]; ++i) {
        const std::uint64_t* own = test_.data() + std::size_t{members[i]} * span;
        std::uint32_t needs = 0;    // places it needs marked that not every member needs
        std::uint32_t forbids = 0;  // places it needs empty that not every member needs
        net::PlaceId place = 0;
        for (std::uint32_t k = 0; k < words_; ++k) {
          const std::uint64_t need = own[k] & ~common[k];
          needs += static_cast<std::uint32_t>(__builtin_popcountll(need));
          forbids += static_cast<std::uint32_t>(__builtin_popcountll(own[words_ + k] & ~common[words_ + k]));
          if (need != 0) place = k * 64 + static_cast<net::PlaceId>(__builtin_ctzll(need));
        }
        if (needs != 1 || forbids != 0) break;
        picked.emplace_back(place, members[i]);
      }
      if (picked.size() != member_begin[g + 1] - member_begin[g]) continue;
      std::sort(picked.begin(), picked.end());
      const net::PlaceId low = picked.front().first;
      const net::PlaceId high = picked.back().first;
      bool distinct = high - low < 1024;
      for (std::size_t i = 1; i < picked.size() && distinct; ++i) distinct = picked[i].first != picked[i - 1].first;
      if (!distinct) continue;
      pick_low_[g] = low;
      pick_offset_[g] = static_cast<std::uint32_t>(pick_table_.size());
      pick_table_.resize(pick_table_.size() + (high - low + 1), NONE);
      for (const auto& [place, t] : picked) {
        pick_table_[pick_offset_[g] + place - low] = t;
        pick_mask_[g * words_ + place / 64] |= std::uint64_t{1} << (place % 64);
      }
    }
  }
  void encode_initial(std::uint8_t* out) const {
    for (std::size_t p = 0; p < initial_.size(); ++p) {
      if (initial_[p] != 0) out[p / 8] = static_cast<std::uint8_t>(out[p / 8] | (1U << (p % 8)));
    }
  }
  static bool observe_new(const std::uint8_t* /*bytes*/) { return false; }
  void load(const std::uint8_t* bytes, Marking& m) const {
    if constexpr (W != 0) {
      // Whole words, then the bytes past the marking cleared: no call to memcpy with a length known at run time.
      for (std::uint32_t k = 0; k < W; ++k) std::memcpy(&m.w[k], bytes + std::size_t{k} * 8, 8);
      m.w[W - 1] &= last_word_;
    } else {
      for (std::uint32_t k = 0; k < words(); ++k) m.w[k] = 0;
      std::memcpy(m.w, bytes, stride_);
    }
  }
  /// Writes the packed marking; may write up to 7 bytes past the stride (the batch buffer has slack).
  void store(const Marking& m, std::uint8_t* bytes) const {
    for (std::uint32_t k = 0; k < words(); ++k) std::memcpy(bytes + std::size_t{k} * 8, &m.w[k], 8);
  }
  template <typename F>
  void for_each_marked(const Marking& m, F&& f) const {
    for (std::uint32_t k = 0; k < words(); ++k) {
      std::uint64_t w = m.w[k];
      while (w != 0) {
        const int b = __builtin_ctzll(w);
        w &= w - 1;
        f(static_cast<net::PlaceId>(k * 64 + static_cast<std::uint32_t>(b)));
      }
    }
  }
  /// What a successor computation reads, as plain pointers: a caller keeps them in registers across its byte
  /// stores (which may alias anything, so a vector's data pointer would be loaded again after each).
  struct Kernel {
    const std::uint64_t* test;  ///< per transition: need, then forbid
    const std::uint64_t* group_test;  ///< per group: what all of its members need, then forbid
    const std::uint64_t* pick_mask;   ///< per group: the places that each enable one member (none: test each)
    const net::PlaceId* pick_low;
    const std::uint32_t* pick_offset;  ///< per group into pick_table, whose entry place - pick_low is the member
    const net::TransitionId* pick_table;
    const std::uint64_t* clear;
    const std::uint64_t* set;
    const std::uint64_t* delta;
    std::uint32_t words_;
    bool overflow_check;

    [[nodiscard]] std::uint32_t words() const {
      if constexpr (W != 0) {
        return W;
      } else {
        return words_;
      }
    }
    [[nodiscard]] bool enabled(net::TransitionId t, const Marking& m) const {
      return passes(test + std::size_t{t} * 2 * words(), m);
    }
    /// Calls f with each enabled member of group g ([first, last)): in id order, or for a group read off the
    /// marking in the order of the places that enable its members.
    template <typename F>
    __attribute__((always_inline)) void each_enabled(std::uint32_t g, const net::TransitionId* first,
                                                     const net::TransitionId* last, const Marking& m, F&& f) const {
      // What every member needs, tested once: the group of a process that is elsewhere fails here. (A single
      // transition's own test is all there is to it.)
      if (last - first > 1 && !passes(group_test + std::size_t{g} * 2 * words(), m)) return;
      if (pick_offset[g] == NO_PICK) {  // so is every single transition
        for (; first != last; ++first) {
          if (enabled(*first, m)) f(*first);
        }
        return;
      }
      const std::uint64_t* mask = pick_mask + std::size_t{g} * words();
      const net::TransitionId* table = pick_table + pick_offset[g];
      const net::PlaceId low = pick_low[g];
      for (std::uint32_t k = 0; k < words(); ++k) {
        std::uint64_t hits = m.w[k] & mask[k];
        while (hits != 0) {
          const auto b = static_cast<std::uint32_t>(__builtin_ctzll(hits));
          hits &= hits - 1;
          f(table[k * 64 + b - low]);
        }
      }
    }
    [[nodiscard]] bool passes(const std::uint64_t* need, const Marking& m) const {
      const std::uint64_t* forbid = need + words();
      if constexpr (W != 0) {
        std::uint64_t bad = 0;
        for (std::uint32_t k = 0; k < W; ++k) bad |= ((m.w[k] & need[k]) ^ need[k]) | (m.w[k] & forbid[k]);
        return bad == 0;
      } else {
        for (std::uint32_t k = 0; k < words_; ++k) {
          if ((m.w[k] & need[k]) != need[k] || (m.w[k] & forbid[k]) != 0) return false;
        }
        return true;
      }
    }
    /// Fires t from m into out. False when the firing puts a second token in a place (pt only): the bit store
    /// does not fit the net, and out is not a marking.
    [[nodiscard]] bool fire(net::TransitionId t, const Marking& m, Marking& out) const {
      const std::uint64_t* c = clear + std::size_t{t} * words();
      const std::uint64_t* s = set + std::size_t{t} * words();
      std::uint64_t clash = 0;
      for (std::uint32_t k = 0; k < words(); ++k) {
        const std::uint64_t kept = m.w[k] & c[k];
        clash |= kept & s[k];
        out.w[k] = kept | s[k];
      }
      return !overflow_check || clash == 0;
    }
    [[nodiscard]] std::uint64_t hash_delta(net::TransitionId t) const { return delta[t]; }
  };
  [[nodiscard]] Kernel kernel() const {
    return {test_.data(),      group_test_.data(), pick_mask_.data(), pick_low_.data(), pick_offset_.data(),
            pick_table_.data(), clear_.data(),      set_.data(),       delta_.data(),    words_,
            overflow_check_};
  }

 private:
  std::uint32_t words_;
  std::uint32_t stride_;
  std::uint64_t last_word_;  ///< the bytes of the last word that belong to the marking
  std::vector<std::uint32_t> initial_;
  [[nodiscard]] std::uint32_t words() const {
    if constexpr (W != 0) {
      return W;
    } else {
      return words_;
    }
  }

  std::vector<std::uint64_t> test_, clear_, set_;
  static constexpr std::uint32_t NO_PICK = UINT32_MAX;
  std::vector<std::uint64_t> group_test_;
  std::vector<std::uint64_t> pick_mask_;
  std::vector<net::PlaceId> pick_low_;
  std::vector<std::uint32_t> pick_offset_;
  std::vector<net::TransitionId> pick_table_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint64_t> delta_;
  bool overflow_check_ = false;
};

/// k-bounded markings as 32-bit counts per place.
class CountMode {
 public:
  static constexpr bool NEEDS_PARENTS = true;
  static constexpr bool INCREMENTAL_HASH = false;
  static std::vector<std::uint64_t> zobrist_keys() { return {}; }
  static void use_groups(const std::vector<std::uint32_t>& /*member_begin*/,
                         const std::vector<net::TransitionId>& /*members*/) {}
  struct Marking {
    std::vector<std::uint32_t> c;
  };

  explicit CountMode(const net::CompiledNet& net) : net_(net), max_seen_(net.place_count(), 0) {}

  [[nodiscard]] std::uint32_t stride() const {
    return static_cast<std::uint32_t>(net_.place_count() * sizeof(std::uint32_t));
  }
  void encode_initial(std::uint8_t* out) const {
    std::memcpy(out, net_.initial.data(), net_.place_count() * sizeof(std::uint32_t));
  }
  /// Records the counts of a new state; true when some place reached a count never seen before.
  bool observe_new(const std::uint8_t* bytes) {
    bool fresh_max = false;
    for (std::size_t p = 0; p < max_seen_.size(); ++p) {
      std::uint32_t v = 0;
      std::memcpy(&v, bytes + p * sizeof(std::uint32_t), sizeof v);
      if (v > max_seen_[p]) {
        max_seen_[p] = v;
        fresh_max = true;
      }
    }
    return fresh_max;
  }
  void load(const std::uint8_t* bytes, Marking& m) const {
    m.c.resize(net_.place_count());
    std::memcpy(m.c.data(), bytes, net_.place_count() * sizeof(std::uint32_t));
  }
  void store(const Marking& m, std::uint8_t* bytes) const {
    std::memcpy(bytes, m.c.data(), m.c.size() * sizeof(std::uint32_t));
  }
  template <typename F>
  void for_each_marked(const Marking& m, F&& f) const {
    for (std::size_t p = 0; p < m.c.size(); ++p) {
      if (m.c[p] != 0) f(static_cast<net::PlaceId>(p));
    }
  }
  [[nodiscard]] bool enabled(net::TransitionId t, const Marking& m) const {
    return net::enabled(net::arcs_of(net_, t), m.c, net_.capacity, net::FreeSignals{});
  }
  /// The successor computation's view of this mode (BitMode's shape).
  struct Kernel {
    const CountMode* mode;
    [[nodiscard]] bool enabled(net::TransitionId t, const Marking& m) const { return mode->enabled(t, m); }
    template <typename F>
    void each_enabled(std::uint32_t /*g*/, const net::TransitionId* first, const net::TransitionId* last, const Marking& m,
                      F&& f) const {
      for (; first != last; ++first) {
        if (enabled(*first, m)) f(*first);
      }
    }
    /// Fires t from m into out; counts always fit.
    [[nodiscard]] bool fire(net::TransitionId t, const Marking& m, Marking& out) const {
      mode->fire(t, m, out);
      return true;
    }
    [[nodiscard]] static std::uint64_t hash_delta(net::TransitionId /*t*/) { return 0; }
  };
  [[nodiscard]] Kernel kernel() const { return {this}; }
  void fire(net::TransitionId t, const Marking& m, Marking& out) const {
    out.c = m.c;
    for (const auto& a : net_.inputs[t]) out.c[a.place] -= a.weight;
    for (const auto& a : net_.outputs[t]) {
      const std::uint64_t after = std::uint64_t{out.c[a.place]} + a.weight;
      // Far beyond any bound a cell needs; the pump check reports long before this on real nets.
      out.c[a.place] = after >= (1ULL << 31) ? (1U << 31) : static_cast<std::uint32_t>(after);
    }
  }

 private:
  const net::CompiledNet& net_;
  std::vector<std::uint32_t> max_seen_;
};

}  // namespace
}  // namespace cellnet::analysis::state_space
