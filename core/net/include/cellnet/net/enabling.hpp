// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The enabling rule of paper eq. 1 with capacities, weights, read arcs and place gates (nets/README.md
/// "Rules"), written once for the engine, the explorer, analysis and `why`. Header-only and templated over the
/// marking, so that each caller keeps its own token layout and the compiler sees through the clauses.

#include <cstdint>
#include <span>

#include "cellnet/net/compiled_net.hpp"

namespace cellnet::net {

/// One clause of eq. 1, named for what refuses: an input or read place short of tokens, an output without room,
/// a permissive gate that is false, an inhibitive gate that is true.
enum class Clause : std::uint8_t { INPUT_SHORT, READ_SHORT, OUTPUT_FULL, PERMISSIVE_FALSE, INHIBITIVE_TRUE };

/// The arcs and gates of one transition as the rule reads them: views into the caller's tables.
struct TransitionArcs {
  std::span<const WeightedPlace> inputs;
  std::span<const WeightedPlace> reads;
  std::span<const WeightedPlace> outputs;
  std::span<const CompiledGate> permissive;
  std::span<const CompiledGate> inhibitive;
};

/// The arcs and gates of `t` as compiled.
inline TransitionArcs arcs_of(const CompiledNet& net, TransitionId t) {
  return {net.inputs[t], net.reads[t], net.outputs[t], net.permissive[t], net.inhibitive[t]};
}

/// True when a place holding `tokens` has room for `weight` more under `capacity` (UNBOUNDED: always).
constexpr bool has_room(std::uint32_t tokens, std::uint32_t weight, std::uint32_t capacity) {
  return capacity == UNBOUNDED || std::uint64_t{tokens} + weight <= capacity;
}

/// True when `t` consumes from `place`.
constexpr bool consumes(const TransitionArcs& t, PlaceId place) {
  for (const auto& a : t.inputs) {
    if (a.place == place) return true;
  }
  return false;
}

/// For analysis: a signal gate is the environment's, free to take the value a transition needs.
struct FreeSignals {
  constexpr bool operator()(const CompiledGate& /*gate*/, bool /*wanted*/) const { return true; }
};

/// Calls `refused(clause, i)` for each clause of eq. 1 that keeps `t` from firing, `i` indexing the arc or gate
/// in its list of `t`; stops at the first for which `refused` returns false. Returns true when none refuses.
/// `tokens[p]` is the marking; `signal_agrees(gate, wanted)` says whether a signal (not place) gate has the
/// value `wanted` (true for a permissive gate, false for an inhibitive one).
///
/// An output needs room for what the firing adds unless the transition also consumes from it (a weighted side
/// loop, which only a pt net can have; a ce net declares it as a read arc). The check of that exception comes
/// last: it runs only when the output would be over its capacity.
/// @note real-time safe when the callbacks are: no allocation, no exception.
template <typename Tokens, typename SignalAgrees, typename Refused>
constexpr bool each_refusal(const TransitionArcs& t, const Tokens& tokens, std::span<const std::uint32_t> capacity,
                            const SignalAgrees& signal_agrees, Refused&& refused) {
  bool ok = true;
  auto refuse = [&](Clause clause, std::size_t i) {
    ok = false;
    return refused(clause, static_cast<std::uint32_t>(i));
  };
  for (std::size_t i = 0; i < t.inputs.size(); ++i) {
    if (tokens[t.inputs[i].place] < t.inputs[i].weight && !refuse(Clause::INPUT_SHORT, i)) return false;
  }
  for (std::size_t i = 0; i < t.reads.size(); ++i) {
    if (tokens[t.reads[i].place] < t.reads[i].weight && !refuse(Clause::READ_SHORT, i)) return false;
  }
  for (std::size_t i = 0; i < t.outputs.size(); ++i) {
    const PlaceId p = t.outputs[i].place;
    if (!has_room(tokens[p], t.outputs[i].weight, capacity[p]) && !consumes(t, p) &&
        !refuse(Clause::OUTPUT_FULL, i)) {
      return false;
    }
  }
  auto agrees = [&](const CompiledGate& g, bool wanted) {
    return g.kind == GateKind::PLACE ? (tokens[g.index] > 0) == wanted : signal_agrees(g, wanted);
  };
  for (std::size_t i = 0; i < t.permissive.size(); ++i) {
    if (!agrees(t.permissive[i], true) && !refuse(Clause::PERMISSIVE_FALSE, i)) return false;
  }
  for (std::size_t i = 0; i < t.inhibitive.size(); ++i) {
    if (!agrees(t.inhibitive[i], false) && !refuse(Clause::INHIBITIVE_TRUE, i)) return false;
  }
  return ok;
}

/// Eq. 1: true when no clause keeps `t` from firing (see each_refusal for the arguments).
/// @note real-time safe: no allocation, no exception.
template <typename Tokens, typename SignalAgrees>
constexpr bool enabled(const TransitionArcs& t, const Tokens& tokens, std::span<const std::uint32_t> capacity,
                       const SignalAgrees& signal_agrees) {
  return each_refusal(t, tokens, capacity, signal_agrees, [](Clause, std::uint32_t) { return false; });
}

}  // namespace cellnet::net
