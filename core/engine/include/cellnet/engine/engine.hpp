#pragma once
/// @file The event-driven firing engine (paper eq. 1 and 2, DESIGN.md "Semantics").

#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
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

/// Receives what the engine does. Called on the thread that drives the engine, inside the call that caused it.
class EngineObserver {
 public:
  virtual ~EngineObserver() = default;
  virtual void on_fire(const FiringEvent& /*event*/) {}
  virtual void on_command(const CommandEvent& /*event*/) {}
  virtual void on_signal(const SignalEvent& /*event*/) {}
  virtual void on_alarm(const AlarmEvent& /*event*/) {}
  virtual void on_hold(const HoldEvent& /*event*/) {}
};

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
  std::uint32_t index;  ///< PlaceId or SignalId (for PLACE gates the PlaceId), TransitionId for CHOICE_PENDING
  std::string text;     ///< the clause, phrased for a user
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
  std::vector<net::TransitionId> round_robin;  ///< per place: the last winner among its consumers (UINT32_MAX: none)
  std::uint64_t firing_seq = 0;
  std::uint64_t command_seq = 0;
  double now = 0;
  bool operator==(const EngineState& other) const;
};

/// Runs one compiled net. Not thread-safe: one thread drives it (the supervisor's engine thread, or a test).
class Engine {
 public:
  /// Starts at the net's initial marking at time 0; every transition is tested once on the first step.
  explicit Engine(std::shared_ptr<const net::CompiledNet> net);
  /// Continues `previous` on another net (hot reload): marking, signal values, forces, running commands (with
  /// their timeouts) and the firing and command counters carry over by place and signal name; a place only
  /// the new net has starts with its initial tokens. A carried running command is not sent again; an action
  /// place that is marked but ran no command in the old net sends one on the first step. Check
  /// reload_refusals() first: whatever it refuses would be dropped here.
  Engine(std::shared_ptr<const net::CompiledNet> net, const Engine& previous);

  /// The net being run.
  [[nodiscard]] const net::CompiledNet& net() const { return *net_; }

  /// Sets an external signal; re-tests only the transitions it gates. Returns true if the value changed
  /// (false for a forced signal, whose write is held until release).
  /// @note real-time safe: no allocation.
  bool set_signal(net::SignalId signal, bool value) noexcept;
  /// Sets the tokens of a mirror place (another controller's, read here only through `place:` gates) to what its
  /// owner reported; re-tests only the transitions it gates. Returns true if the value changed.
  /// @note real-time safe: no allocation.
  bool set_mirror(net::PlaceId place, std::uint32_t tokens) noexcept;
  /// Reports the end of the command that action place `place` sent. Ignored (returns false) when the
  /// place holds no running command, or `command_seq` (when not 0) names an older one, so a late or
  /// repeated status cannot fire anything twice.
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
  /// Fires until no transition is enabled or `max_firings` were fired; returns how many fired.
  std::uint64_t run(std::uint64_t max_firings = UINT64_MAX) noexcept;

  /// Arms or disarms a breakpoint: the engine holds (fires nothing at all) just before `t` would fire,
  /// until resume(). Signals and statuses still arrive while held; they are tested after the resume.
  /// @note One branch on the firing path while no breakpoint is armed.
  void set_breakpoint(net::TransitionId t, bool armed) noexcept;
  /// The transition the engine is held before, or -1 when it runs.
  [[nodiscard]] std::int64_t held() const noexcept { return held_transition_; }
  /// Lets a held engine go on: the held transition fires (if still enabled) on the next step. False when not held.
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
  /// The seq of the command action place `p` is waiting for, 0 when none.
  [[nodiscard]] std::uint64_t running_command(net::PlaceId p) const { return running_command_[p]; }
  /// Action places whose command has been sent and not yet ended.
  [[nodiscard]] std::vector<net::PlaceId> running_commands() const;
  [[nodiscard]] double now() const { return now_; }
  [[nodiscard]] std::uint64_t firings() const { return firing_seq_; }

  /// A copy of everything the engine would need to go on elsewhere.
  [[nodiscard]] EngineState state() const;
  /// Continues from `state` (of an engine of the same net): no observer hears of it, no command is sent, and
  /// every transition is tested again on the next step. A `random` policy's generator is seeded anew.
  void restore(const EngineState& state);
  /// Sends the command of marked action place `p` that no device was sent yet (a resumed journal's firing that
  /// marked `p` was journaled, its command was not): as if the token had just arrived.
  void start_command(net::PlaceId p) noexcept;

  /// Adds an observer; it must outlive the engine or be removed first.
  void add_observer(EngineObserver* observer);
  /// Removes an observer added before.
  void remove_observer(EngineObserver* observer);

 private:
  struct Deadline {
    double at;
    net::PlaceId place;
    std::uint64_t command_seq;
  };
  /// Offsets of one transition's arcs and gates in the flat arrays below (CSR, for cache-friendly tests).
  struct Row {
    std::uint32_t in, read, out, arcs_end;  ///< [in, read) consumed, [read, out) read, [out, arcs_end) produced
    std::uint32_t perm, inhib, gates_end;   ///< [perm, inhib) permissive, [inhib, gates_end) inhibitive
  };

  void build_tables();
  void enqueue(net::TransitionId t) noexcept;
  void apply_signal(net::SignalId s, std::uint8_t value) noexcept;
  void announce_unsent() noexcept;
  void enqueue_front(net::TransitionId t) noexcept;
  [[nodiscard]] bool hits_breakpoint(net::TransitionId t) noexcept;
  void touch_place(net::PlaceId p) noexcept;
  void change_signal(net::SignalId s, bool value) noexcept;
  /// The arcs and gates of t, as eq. 1 (net/enabling.hpp) reads them, from the flat arrays below. Inline: it is
  /// on the firing path of every test of a transition.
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
  std::vector<std::uint32_t> touch_begin_;     ///< per place, into touch_list_ (CSR of place_touches)
  std::vector<net::TransitionId> touch_list_;
  std::vector<std::uint32_t> consumer_begin_;  ///< per place, into consumer_list_ (CSR of place_consumers)
  std::vector<net::TransitionId> consumer_list_;
  std::vector<std::int64_t> alarm_signal_;  ///< per action: signal raised on timeout, -1 when none
  std::vector<net::SignalId> done_signal_;       ///< per place: its `done:P` signal (`failed:P` is the next one)

  std::vector<std::uint32_t> tokens_;
  std::vector<std::uint8_t> signals_;
  std::vector<std::uint8_t> forced_;  ///< per signal: 1 while an operator forces it
  std::vector<std::uint8_t> held_;    ///< per forced signal: the value it takes on release
  std::vector<net::PlaceId> unannounced_;  ///< commands sent while building, before any observer could hear them
  std::vector<std::uint8_t> queued_;
  std::vector<net::TransitionId> queue_;  ///< FIFO ring of transitions to re-test; each is in it at most once
  std::size_t queue_head_ = 0;
  std::size_t queue_size_ = 0;
  std::vector<std::uint8_t> chosen_;
  std::vector<std::uint8_t> waiting_choice_;
  std::vector<net::TransitionId> round_robin_;       ///< per place: the last winner among its consumers
  std::vector<std::uint64_t> running_command_;  ///< per place: seq of the command it sent, 0 when none runs
  std::vector<Deadline> deadlines_;             ///< few at a time; scanned on advance_time
  std::vector<net::TransitionId> scratch_;           ///< conflict set, reserved once so firing never allocates
  std::vector<EngineObserver*> observers_;
  std::mt19937_64 rng_;
  double now_ = 0;
  std::uint64_t firing_seq_ = 0;
  std::uint64_t command_seq_ = 0;
  std::vector<std::uint8_t> breakpoint_;  ///< per transition, 1 when armed
  std::uint32_t breakpoints_armed_ = 0;
  std::int64_t held_transition_ = -1;  ///< the transition a breakpoint holds the engine before, -1 when none
  std::int64_t pass_once_ = -1;  ///< resumed: this transition fires once despite its breakpoint
};

}  // namespace cellnet::engine
