// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The event-driven firing engine (paper eq. 1 and 2, DESIGN.md "Semantics").

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/enabling.hpp"

namespace cellnet::engine {

/// How a device reports the end of a command.
enum class CommandStatus { DONE, FAILED };

/// A transition fired.
struct FiringEvent {
  net::TransitionId transition;
  std::uint64_t seq;  ///< 1 for the first firing of this engine
  double time;
};

/// An action place became marked: its device must run the subtask (ActionBinding `net.actions[action]`).
struct CommandEvent {
  net::PlaceId place;
  std::uint32_t action;
  std::uint64_t command_seq;  ///< unique per command sent by this engine, starting at 1
  double time;
};

/// A signal changed value (external, status, or alarm).
struct SignalEvent {
  net::SignalId signal;
  bool value;
  double time;
};

/// An alarm was raised: a command of `place` did not end within its timeout, or failed.
struct AlarmEvent {
  net::SignalId signal;
  net::PlaceId place;
  double time;
};

/// The engine stopped before firing a transition that carries a breakpoint (it holds until resume()).
struct HoldEvent {
  net::TransitionId transition;
  bool held;  ///< true when the hold begins, false when resume() lets it go
  double time;
};

/// A command ended: the engine took its device's status (a late, repeated or unknown status never appears).
struct StatusEvent {
  net::PlaceId place;
  std::uint64_t command_seq;
  CommandStatus status;
  double time;
};

/// An operator forced a signal (`forced`) or released it; `value` is the signal's value now.
struct ForceEvent {
  net::SignalId signal;
  bool forced;
  bool value;
  double time;
};

/// One thing the engine did, in the order it did it.
using EngineEvent =
    std::variant<FiringEvent, CommandEvent, SignalEvent, AlarmEvent, HoldEvent, StatusEvent, ForceEvent>;

/// What the engine did since the caller last drained it: a fixed-capacity list, allocated once, that the
/// engine appends to and never grows, so that no call of the engine allocates, blocks or calls anyone.
/// @note Owned by the engine and used on the thread that drives it.
class EngineOutbox {
 public:
  /// An outbox that holds at most `capacity` events.
  explicit EngineOutbox(std::size_t capacity)
      : events_(capacity > 0 ? std::make_unique<EngineEvent[]>(capacity) : nullptr), capacity_(capacity) {}
  EngineOutbox(const EngineOutbox& other) : EngineOutbox(other.capacity_) {
    std::copy(other.events().begin(), other.events().end(), events_.get());
    size_ = other.size_;
    dropped_ = other.dropped_;
  }
  EngineOutbox& operator=(const EngineOutbox& other) {
    if (this != &other) *this = EngineOutbox(other);
    return *this;
  }
  EngineOutbox(EngineOutbox&& other) noexcept
      : events_(std::move(other.events_)),
        capacity_(std::exchange(other.capacity_, 0)),
        size_(std::exchange(other.size_, 0)),
        dropped_(std::exchange(other.dropped_, 0)) {}
  EngineOutbox& operator=(EngineOutbox&& other) noexcept {
    events_ = std::move(other.events_);
    capacity_ = std::exchange(other.capacity_, 0);
    size_ = std::exchange(other.size_, 0);
    dropped_ = std::exchange(other.dropped_, 0);
    return *this;
  }
  ~EngineOutbox() = default;

  /// Appends an event (any alternative of EngineEvent, written in place); when full, counts it as dropped
  /// instead (a caller that drains as Engine says never sees that). Inline: it is on the path of every
  /// firing.
  template <class Event>
  void push(const Event& event) noexcept {
    if (size_ == capacity_) {
      ++dropped_;
      return;
    }
    events_[size_++] = event;
  }
  /// The events, oldest first.
  [[nodiscard]] std::span<const EngineEvent> events() const noexcept { return {events_.get(), size_}; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  /// Free slots.
  [[nodiscard]] std::size_t room() const noexcept { return capacity_ - size_; }
  /// Events that found the outbox full and were lost.
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }
  /// Empties it (keeps the capacity).
  void clear() noexcept { size_ = 0; }

 private:
  static_assert(std::is_trivially_copyable_v<EngineEvent>, "appending is a plain copy");
  std::unique_ptr<EngineEvent[]> events_;
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

/// The action places whose commands a firing sent: the places of the CommandEvents that follow it in `after`
/// (the outbox past the firing), up to the next firing.
std::vector<net::PlaceId> commands_of_firing(std::span<const EngineEvent> after);

/// One clause of the enabling rule that keeps a transition from firing (the answer to "why").
struct Blocker {
  enum class Kind {
    INPUT_EMPTY,
    READ_EMPTY,
    OUTPUT_FULL,
    PERMISSIVE_FALSE,
    INHIBITIVE_TRUE,
    WAITING_COMMAND,  ///< a permissive `done:P` is false because the command of P still runs (index: P)
    FORCED,           ///< a gate holds the blocking value because an operator forced it (index: the signal)
    CHOICE_PENDING,
  };
  Kind kind;
  std::uint32_t
      index;         ///< PlaceId or SignalId (for PLACE gates the PlaceId), TransitionId for CHOICE_PENDING
  std::string text;  ///< the clause, phrased for a user
};

/// The clause's name for scripts: input_empty, read_empty, output_full, permissive_false, inhibitive_true,
/// waiting_command, forced, choice_pending.
const char* to_string(Blocker::Kind kind);
/// Everything an engine needs to go on where another engine of the same net left off (journal and resume).
struct EngineState {
  /// A command's timeout still to come.
  struct PendingTimeout {
    double at;  ///< cell clock
    net::PlaceId place;
    std::uint64_t command_seq;
  };
  std::vector<std::uint32_t> tokens;           ///< per place
  std::vector<std::uint8_t> signals;           ///< per signal, 0 or 1
  std::vector<std::uint64_t> running_command;  ///< per place, 0 when none runs
  std::vector<PendingTimeout> timeouts;
  std::vector<net::TransitionId>
      round_robin;  ///< per place: the last winner among its consumers (UINT32_MAX: none)
  std::uint64_t firing_seq = 0;
  std::uint64_t command_seq = 0;
  double now = 0;
  bool operator==(const EngineState& other) const;
};

/// Runs one compiled net.
///
/// The cycle is one-way (read, update, write): the caller feeds inputs (set_signal, report_status,
/// advance_time,
/// ...), lets the engine fire (run), then drains the outbox (drain) and acts on what happened: journals,
/// traces, sends commands. Nothing inside the engine calls out, so its state is never seen half updated.
/// Every input and every firing appends its events to the outbox, which is reserved at construction from the
/// net's size: run() stops firing before a firing could find the outbox full (blocked_by_outbox() says so),
/// and needs_drain() tells a caller feeding many inputs when to drain first. So no call allocates or throws.
/// @note Not thread-safe: one thread drives it, the supervisor's engine thread or a test, and calls every
/// member; other threads reach it only through that thread (the supervisor posts control tasks to it).
/// Every `noexcept` member is real-time safe: no allocation, no lock, no I/O, no call into other code.
class Engine {
 public:
  /// Starts at the net's initial marking at time 0; every transition is tested once on the first step.
  explicit Engine(std::shared_ptr<const net::CompiledNet> net);
  /// Continues `previous` on another net (hot reload): marking, signal values, forces, running commands (with
  /// their timeouts) and the firing and command counters carry over by place and signal name; a place only
  /// the new net has starts with its initial tokens. A carried running command is not sent again; an action
  /// place that is marked but ran no command in the old net sends one (in this engine's outbox). Drain
  /// `previous` first (its events name the old net's places), and check reload_refusals(): whatever it
  /// refuses would be dropped here.
  Engine(std::shared_ptr<const net::CompiledNet> net, const Engine& previous);

  /// The net being run.
  [[nodiscard]] const net::CompiledNet& net() const { return *net_; }

  /// Sets an external signal; re-tests only the transitions it gates and re-evaluates only the derived signals
  /// that read it. Returns true if the value changed (false for a forced signal, whose write is held until
  /// release, and for a derived signal, which only its inputs set).
  /// @note real-time safe: no allocation.
  bool set_signal(net::SignalId signal, bool value) noexcept;
  /// Sets the latest value of a sample a derived signal compares (index into net().samples); re-evaluates only
  /// the derived signals that read it. Returns true if the value changed.
  /// @note real-time safe: no allocation.
  bool set_sample(std::uint32_t sample, double value) noexcept;
  /// The latest value of a compared sample (0 until one arrives).
  [[nodiscard]] double sample(std::uint32_t sample) const { return samples_[sample]; }
  /// Sets the tokens of a mirror place (another controller's, read here only through `place:` gates) to what
  /// its owner reported; re-tests only the transitions it gates. Returns true if the value changed.
  /// @note real-time safe: no allocation.
  bool set_mirror(net::PlaceId place, std::uint32_t tokens) noexcept;
  /// Reports the end of the command that action place `place` sent (appends a StatusEvent). Ignored (returns
  /// false) when the place holds no running command, or `command_seq` (when not 0) names an older one, so a
  /// late or repeated status cannot fire anything twice.
  bool report_status(net::PlaceId place, CommandStatus status, std::uint64_t command_seq = 0) noexcept;
  /// Forces a signal to `value` until release(). Meanwhile every write of it (set_signal, a command's status,
  /// acknowledge) is held back, not lost: the last one applies on release. Re-tests what the signal gates.
  /// @note real-time safe: no allocation.
  void force(net::SignalId signal, bool value) noexcept;
  /// Ends the force of a signal, which then takes the last value written while it was forced (its value from
  /// before the force when none was). Returns false when it was not forced.
  bool release(net::SignalId signal) noexcept;
  /// True while a signal is forced.
  [[nodiscard]] bool forced(net::SignalId id) const { return forced_[id] != 0; }
  /// The value a forced signal takes on release.
  [[nodiscard]] bool held(net::SignalId id) const { return held_[id] != 0; }
  /// Operator choice for `external` arbitration: lets `transition` win its conflict once.
  void choose(net::TransitionId transition) noexcept;
  /// Acknowledges an alarm: clears its signal. Returns false when it was not raised.
  bool acknowledge(net::SignalId alarm) noexcept;
  /// Moves the clock forward; raises the alarm of every command whose timeout has passed.
  void advance_time(double now) noexcept;
  /// Seconds until the earliest pending timeout, or a negative number when none is pending.
  [[nodiscard]] double next_deadline() const noexcept;

  /// Fires one enabled transition (after arbitration). False when none is enabled.
  /// @note real-time safe: no allocation on the firing path.
  bool step() noexcept;
  /// Fires until no transition is enabled, `max_firings` were fired, or the outbox has no room for another
  /// firing (then blocked_by_outbox(): drain and run again); returns how many fired.
  std::uint64_t run(std::uint64_t max_firings = UINT64_MAX) noexcept;

  /// What happened since the last drain, in order.
  [[nodiscard]] std::span<const EngineEvent> outbox() const noexcept { return outbox_.events(); }
  /// Hands each event of the outbox to `visit`, oldest first, then empties it. Events that `visit`'s own
  /// calls of the engine append are handed over too, in order. `visit` takes each kind of event (a visitor
  /// for std::visit, such as base::Overloaded).
  template <class Visit>
  void drain(Visit&& visit) {
    for (std::size_t i = 0; i < outbox_.size(); ++i) {
      const EngineEvent event = outbox_.events()[i];  // a copy: visit may append
      std::visit(visit, event);
    }
    outbox_.clear();
  }
  /// Forgets what the outbox holds (a caller that does not care what happened, like a benchmark).
  void clear_outbox() noexcept { outbox_.clear(); }
  /// True when the outbox is too full for the next input and its consequences: drain before feeding more.
  [[nodiscard]] bool needs_drain() const noexcept { return outbox_.room() < outbox_.capacity() / 2; }
  /// True when the last run() stopped with transitions still to test because the outbox had no room.
  [[nodiscard]] bool blocked_by_outbox() const noexcept { return blocked_by_outbox_; }
  /// Events lost to a full outbox (0 for a caller that drains as needs_drain() says).
  [[nodiscard]] std::uint64_t outbox_dropped() const noexcept { return outbox_.dropped(); }

  /// Arms or disarms a breakpoint: the engine holds (fires nothing at all) just before `t` would fire,
  /// until resume(). Signals and statuses still arrive while held; they are tested after the resume.
  /// @note One branch on the firing path while no breakpoint is armed.
  void set_breakpoint(net::TransitionId t, bool armed) noexcept;
  /// The transition the engine is held before, or -1 when it runs.
  [[nodiscard]] std::int64_t held() const noexcept { return held_transition_; }
  /// Lets a held engine go on: the held transition fires (if still enabled) on the next step. False when not
  /// held.
  bool resume() noexcept;

  /// Tokens per place.
  [[nodiscard]] std::span<const std::uint32_t> marking() const { return tokens_; }
  /// Current value of a signal.
  [[nodiscard]] bool signal(net::SignalId id) const { return signals_[id] != 0; }
  /// Enabling rule without arbitration.
  [[nodiscard]] bool enabled(net::TransitionId t) const noexcept;
  /// Every clause that keeps `t` from firing now; empty when it may fire.
  [[nodiscard]] std::vector<Blocker> why(net::TransitionId t) const;
  /// True when no transition is enabled (a choice may still be pending for `external` conflicts).
  [[nodiscard]] bool quiescent() const noexcept;
  /// Transitions waiting for an operator choice (`external` arbitration).
  [[nodiscard]] std::vector<net::TransitionId> pending_choices() const;
  /// The action place whose running command is `command_seq`, or -1 when no place waits for it (it ended, was
  /// abandoned, or never was).
  [[nodiscard]] std::int64_t place_of_command(std::uint64_t command_seq) const noexcept;
  /// True while some action place waits for the end of its command.
  [[nodiscard]] bool any_command_running() const noexcept;
  /// The seq of the command action place `p` is waiting for, 0 when none.
  [[nodiscard]] std::uint64_t running_command(net::PlaceId p) const { return running_command_[p]; }
  /// Action places whose command has been sent and not yet ended.
  [[nodiscard]] std::vector<net::PlaceId> running_commands() const;
  [[nodiscard]] double now() const { return now_; }
  [[nodiscard]] std::uint64_t firings() const { return firing_seq_; }

  /// A copy of everything the engine would need to go on elsewhere.
  [[nodiscard]] EngineState state() const;
  /// Continues from `state` (of an engine of the same net): the outbox is emptied (the commands of the
  /// initial marking were not sent), no command is sent, and every transition is tested again on the next
  /// step. A `random` policy's generator is seeded anew.
  void restore(const EngineState& state);
  /// Sends the command of marked action place `p` that no device was sent yet (a resumed journal's firing
  /// that marked `p` was journaled, its command was not): as if the token had just arrived.
  void start_command(net::PlaceId p) noexcept;

 private:
  struct Deadline {
    double at;
    net::PlaceId place;
    std::uint64_t command_seq;
  };
  /// Offsets of one transition's arcs and gates in the flat arrays below (CSR, for cache-friendly tests).
  struct Row {
    std::uint32_t in, read, out,
        arcs_end;  ///< [in, read) consumed, [read, out) read, [out, arcs_end) produced
    std::uint32_t perm, inhib, gates_end;  ///< [perm, inhib) permissive, [inhib, gates_end) inhibitive
  };

  void build_tables();
  void enqueue(net::TransitionId t) noexcept;
  void apply_signal(net::SignalId s, std::uint8_t value) noexcept;
  template <class Event>
  void emit(const Event& event) noexcept {
    outbox_.push(event);
  }
  [[nodiscard]] static std::size_t firing_events(const net::CompiledNet& net, net::TransitionId t) noexcept;
  void enqueue_front(net::TransitionId t) noexcept;
  [[nodiscard]] bool hits_breakpoint(net::TransitionId t) noexcept;
  void touch_place(net::PlaceId p) noexcept;
  void change_signal(net::SignalId s, bool value) noexcept;
  /// Sets derived signal `d` (index into net().derived) to its expression's value now.
  void refresh_derived(std::uint32_t d) noexcept;
  void refresh_all_derived() noexcept;
  /// The arcs and gates of t, as eq. 1 (net/enabling.hpp) reads them, from the flat arrays below. Inline: it
  /// is on the firing path of every test of a transition.
  [[nodiscard]] net::TransitionArcs arcs_of(net::TransitionId t) const noexcept {
    const Row& r = rows_[t];
    const net::WeightedPlace* arcs = arcs_.data();
    const net::CompiledGate* gates = gates_.data();
    return {{arcs + r.in, arcs + r.read},
            {arcs + r.read, arcs + r.out},
            {arcs + r.out, arcs + r.arcs_end},
            {gates + r.perm, gates + r.inhib},
            {gates + r.inhib, gates + r.gates_end}};
  }
  net::TransitionId arbitrate(net::TransitionId t, bool& wait) noexcept;
  void fire(net::TransitionId t) noexcept;
  void send_command(net::PlaceId p) noexcept;
  void end_command(net::PlaceId p) noexcept;
  void raise_alarm(net::SignalId alarm, net::PlaceId place) noexcept;

  std::shared_ptr<const net::CompiledNet> net_;
  std::vector<Row> rows_;
  std::vector<net::WeightedPlace> arcs_;
  std::vector<net::CompiledGate> gates_;
  std::vector<std::uint32_t> touch_begin_;  ///< per place, into touch_list_ (CSR of place_touches)
  std::vector<net::TransitionId> touch_list_;
  std::vector<std::uint32_t> consumer_begin_;  ///< per place, into consumer_list_ (CSR of place_consumers)
  std::vector<net::TransitionId> consumer_list_;
  std::vector<std::int64_t> alarm_signal_;  ///< per action: signal raised on timeout, -1 when none
  std::vector<net::SignalId> done_signal_;  ///< per place: its `done:P` signal (`failed:P` is the next one)

  std::vector<std::uint32_t> tokens_;
  std::vector<std::uint8_t> signals_;
  std::vector<std::uint8_t> forced_;  ///< per signal: 1 while an operator forces it
  std::vector<std::uint8_t> held_;    ///< per forced signal: the value it takes on release
  std::vector<double> samples_;       ///< per compared sample (net().samples): its latest value
  std::vector<std::uint8_t> queued_;
  std::vector<net::TransitionId> queue_;  ///< FIFO ring of transitions to re-test; each is in it at most once
  std::size_t queue_head_ = 0;
  std::size_t queue_size_ = 0;
  std::vector<std::uint8_t> chosen_;
  std::vector<std::uint8_t> waiting_choice_;
  std::vector<net::TransitionId> round_robin_;  ///< per place: the last winner among its consumers
  std::vector<std::uint64_t> running_command_;  ///< per place: seq of the command it sent, 0 when none runs
  std::vector<Deadline> deadlines_;             ///< few at a time; scanned on advance_time
  std::vector<net::TransitionId> scratch_;      ///< conflict set, reserved once so firing never allocates
  std::size_t firing_room_ = 1;  ///< outbox slots the busiest firing needs (and a hold before it)
  EngineOutbox outbox_{0};
  bool blocked_by_outbox_ = false;
  std::mt19937_64 rng_;
  double now_ = 0;
  std::uint64_t firing_seq_ = 0;
  std::uint64_t command_seq_ = 0;
  std::vector<std::uint8_t> breakpoint_;  ///< per transition, 1 when armed
  std::uint32_t breakpoints_armed_ = 0;
  std::int64_t held_transition_ = -1;  ///< the transition a breakpoint holds the engine before, -1 when none
  std::int64_t pass_once_ = -1;        ///< resumed: this transition fires once despite its breakpoint
};

}  // namespace cellnet::engine
