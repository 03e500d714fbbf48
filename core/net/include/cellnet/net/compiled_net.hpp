// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The compiled net: the paper's "tabular form" with dense indices and bit-set incidence.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "cellnet/net/condition.hpp"
#include "cellnet/net/gate.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::net {

using PlaceId = std::uint32_t;
using TransitionId = std::uint32_t;
using SignalId = std::uint32_t;

/// A place index with the arc weight.
struct WeightedPlace {
  PlaceId place;
  std::uint32_t weight;
};

/// A gate resolved to an index: a signal in the signal table, or a place for `place:P`.
struct CompiledGate {
  GateKind kind;
  std::uint32_t index;  ///< SignalId for SIGNAL/DONE/FAILED/TIMEOUT, PlaceId for PLACE
};

/// Fixed-size set of indices as 64-bit words (one bit per place).
class BitSet {
 public:
  BitSet() = default;
  /// A set able to hold indices below `size`, all clear.
  explicit BitSet(std::size_t size) : words_((size + 63) / 64, 0) {}
  void set(std::size_t i) { words_[i / 64] |= std::uint64_t{1} << (i % 64); }
  [[nodiscard]] bool test(std::size_t i) const { return (words_[i / 64] >> (i % 64)) & 1U; }
  [[nodiscard]] std::span<const std::uint64_t> words() const { return words_; }

 private:
  std::vector<std::uint64_t> words_;
};

/// The kind of a signal-table entry: an external signal, or one of an action place's status signals.
struct SignalInfo {
  std::string name;  ///< as written in gates: `start`, `done:grasp`, `timeout:move`
  GateKind kind;
  PlaceId place;  ///< for DONE/FAILED/TIMEOUT: the action place; unused for SIGNAL
};

/// A shared variable with its mutex place resolved.
struct CompiledVariable {
  std::string name;
  std::uint32_t doubles = 0;
  std::int64_t mutex_place = -1;  ///< PlaceId, or -1 for a variable with a fixed `writer`
  std::string writer;             ///< the writing device when mutex_place is -1
  base::SourceLocation where;
};

/// What firing a transition does to a shared variable's holder (P and V of paper Fig. 18).
struct VariableHandover {
  std::uint32_t variable;  ///< index into CompiledNet::variables
  std::int32_t action;  ///< grant to the device of this action (index into actions), or -1: clear the holder
};

/// A sample value a derived signal compares: value `index` of sample `name` (`DEVICE.SAMPLE[index]`).
struct SampleInput {
  std::string name;  ///< DEVICE.SAMPLE, as the supervisor names a device's sample
  std::uint32_t index = 0;
};

/// A derived signal (net/derived_signal.hpp) with its expression bound: a bare name's id is a SignalId, a
/// compared name's an index into CompiledNet::samples.
struct DerivedSignal {
  std::string name;
  SignalId signal = 0;
  std::string text;
  Condition expression;
  std::vector<SignalId> signal_inputs;
  std::vector<std::uint32_t> sample_inputs;
  base::SourceLocation where;
};

/// Immutable after compile(); shared by the engine, analysis and exporters.
struct CompiledNet {
  std::string name;
  std::string file;
  Semantics semantics = Semantics::CE;
  Policy policy = Policy::FIRST;
  std::uint64_t seed = 0;
  std::int64_t cycle = -1;  ///< TransitionId of the net's `cycle:` transition, or -1 when it declares none
  /// The macro places the net was expanded from (qualified ids, each before its inner ones): the elements of
  /// macro M are those named `M/...`.
  std::vector<std::string> macros;

  // Places.
  std::vector<std::string> place_ids;
  std::vector<std::string> place_labels;
  std::vector<std::optional<Position>> place_position;  ///< where to draw it (`position:` or `layout:`), if known
  std::vector<std::uint32_t> initial;   ///< tokens in the initial marking
  std::vector<std::uint32_t> capacity;  ///< UNBOUNDED under PT
  std::vector<std::string> place_controller;
  std::vector<bool> place_mutex;
  std::vector<std::int32_t> place_action;  ///< index into `actions`, or -1
  std::vector<ActionBinding> actions;
  std::vector<PlaceId> action_place;  ///< the place of each action

  // Transitions.
  std::vector<std::string> transition_ids;
  std::vector<std::string> transition_labels;
  std::vector<std::optional<Position>> transition_position;
  std::vector<int> priority;
  std::vector<std::string> transition_controller;
  std::vector<std::vector<WeightedPlace>> inputs;   ///< consumed places (not read arcs)
  std::vector<std::vector<WeightedPlace>> outputs;  ///< produced places (not read arcs)
  std::vector<std::vector<WeightedPlace>> reads;    ///< tested, never changed
  std::vector<std::vector<CompiledGate>> permissive;
  std::vector<std::vector<CompiledGate>> inhibitive;
  std::vector<std::vector<bool>>
      implicit_done;                ///< per permissive gate: added by compile for an action place
  std::vector<BitSet> input_mask;   ///< bit per place: consumed
  std::vector<BitSet> output_mask;  ///< bit per place: produced
  std::vector<BitSet> read_mask;    ///< bit per place: read arc

  // Shared variables, and per transition the holder changes its firing makes: clears (V: it puts a mutex
  // place's token back) before grants (P: it takes the token and marks an action place of the new holder).
  std::vector<CompiledVariable> variables;
  std::vector<std::vector<VariableHandover>> handovers;

  // Signals: external ones first, then status signals of action places.
  std::vector<SignalInfo> signals;
  std::unordered_map<std::string, SignalId> signal_index;

  // Derived signals (`derived:`), in declaration order: each reads only signals and derived signals before it.
  std::vector<DerivedSignal> derived;
  std::vector<SampleInput> samples;  ///< the sample values derived signals compare
  std::unordered_map<std::string, std::vector<std::uint32_t>> sample_index;  ///< DEVICE.SAMPLE -> its `samples`
  std::vector<std::vector<std::uint32_t>> signal_readers;  ///< per signal: the derived signals that read it
  std::vector<std::vector<std::uint32_t>> sample_readers;  ///< per entry of `samples`: the derived signals reading it
  std::vector<std::int32_t> derived_of;  ///< per signal: its index in `derived`, or -1 (set from outside)

  // Reverse incidence for the event-driven engine.
  std::vector<std::vector<TransitionId>> place_touches;    ///< transitions whose enabling reads the place
  std::vector<std::vector<TransitionId>> place_consumers;  ///< transitions consuming from the place
  std::vector<std::vector<TransitionId>> signal_touches;   ///< transitions gated by the signal

  [[nodiscard]] std::size_t place_count() const { return place_ids.size(); }
  [[nodiscard]] std::size_t transition_count() const { return transition_ids.size(); }
  /// True when every capacity is 1 and every weight 1 (the paper's condition-event net).
  [[nodiscard]] bool is_condition_event() const;
  /// Index of a place id, or -1.
  [[nodiscard]] std::int64_t find_place(const std::string& id) const;
  /// Index of a transition id, or -1.
  [[nodiscard]] std::int64_t find_transition(const std::string& id) const;
  /// Index of a shared variable by its exact name or the unique qualified name ending in `/name`, or -1.
  [[nodiscard]] std::int64_t find_variable(const std::string& name) const;
  /// Index of a signal name, or -1.
  [[nodiscard]] std::int64_t find_signal(const std::string& name) const;
  /// True when `signal` is a derived signal (computed from others; nothing outside sets it).
  [[nodiscard]] bool is_derived(SignalId signal) const { return derived_of[signal] >= 0; }
  /// True when an action raises `signal` when its command times out (its `alarm:`).
  [[nodiscard]] bool is_action_alarm(SignalId signal) const;
  /// True when `signal` is an alarm: a `failed:P` or `timeout:P`, or an action's `alarm:`.
  [[nodiscard]] bool is_alarm(SignalId signal) const;
};

/// Compiles a flat, valid net (as returned by load_net). An action place's output transitions that name no
/// status gate of that place get an implicit permissive `done:P`.
std::shared_ptr<const CompiledNet> compile(const Net& net);

/// Compiles with another semantics than the net's own (analysis `--semantics`).
std::shared_ptr<const CompiledNet> compile(const Net& net, Semantics semantics);

}  // namespace cellnet::net
