// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The token game of `cellnet sim`: an engine driven by a script or by random signals, in simulated time.

#include <map>
#include <optional>
#include <queue>
#include <random>
#include <string>

#include "cellnet/engine/engine.hpp"
#include "cellnet/engine/sim_script.hpp"

namespace cellnet::engine {

/// Limits and the source of signals.
struct SimOptions {
  std::uint64_t max_firings = 100000;
  double max_time = 1e9;               ///< simulated seconds
  std::optional<std::uint64_t> seed;   ///< random signals and durations (used when the script is empty)
  bool random = false;                 ///< drive external signals and command ends at random
};

/// Hears what a simulation does, in order: the engine's events (handed on from its outbox after each input and
/// each firing) and the end statuses the simulator reports.
/// @note Called on the thread that runs the simulator, between two engine calls (never inside one).
class SimObserver {
 public:
  virtual ~SimObserver() = default;
  virtual void on_fire(const FiringEvent& /*event*/) {}
  virtual void on_command(const CommandEvent& /*event*/) {}
  virtual void on_signal(const SignalEvent& /*event*/) {}
  virtual void on_alarm(const AlarmEvent& /*event*/) {}
  virtual void on_hold(const HoldEvent& /*event*/) {}
  virtual void on_status(net::PlaceId /*place*/, CommandStatus /*status*/, double /*time*/) {}
};

/// What a run did.
struct SimSummary {
  std::uint64_t firings = 0;
  std::uint64_t commands = 0;
  std::uint64_t alarms = 0;
  std::map<std::string, std::uint64_t> commands_per_device;
  double end_time = 0;
  std::string stop_reason;  ///< "quiescent", "step limit", "time limit", "stalled" (random signals moved nothing)
  std::string stop_detail;  ///< what a quiescent net waits for, or why it stalled
  std::vector<std::uint32_t> final_marking;
};

/// Drives one engine in discrete simulated time.
class Simulator {
 public:
  Simulator(std::shared_ptr<const net::CompiledNet> net, SimScript script, SimOptions options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;
  /// Adds an observer of firings, commands, signals, alarms and statuses.
  void add_observer(SimObserver* observer);
  /// Runs until quiescent with nothing scheduled, or a limit is reached.
  SimSummary run();
  /// The engine, for reading the marking after a run.
  [[nodiscard]] const Engine& engine() const { return engine_; }

 private:
  struct Event {
    double at;
    std::uint64_t order;
    enum class Kind { TIMED, STATUS, RANDOM_TOGGLE } kind;
    std::size_t index;           ///< TimedAction index, or SignalId for RANDOM_TOGGLE
    net::PlaceId place;               ///< STATUS
    std::uint64_t command_seq;   ///< STATUS
    CommandStatus status;        ///< STATUS
    bool operator>(const Event& o) const { return at != o.at ? at > o.at : order > o.order; }
  };
  void schedule(Event e);
  void apply(const Event& e);
  /// Hands the engine's outbox to the observers (and to on_command).
  void drain();
  /// Fires one transition at a time, draining after each, so that a script's trigger acts before the next
  /// firing; returns how many fired.
  std::uint64_t fire(std::uint64_t max_firings);
  void on_command(const CommandEvent& e);
  /// Hands a status the engine took to the observers.
  void report(net::PlaceId place, CommandStatus status, std::uint64_t command_seq);

  std::shared_ptr<const net::CompiledNet> net_;
  SimScript script_;
  SimOptions options_;
  Engine engine_;
  std::vector<SimObserver*> observers_;
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events_;
  std::vector<std::uint64_t> trigger_counts_;
  std::mt19937_64 rng_;
  std::uint64_t order_ = 0;
  SimSummary summary_;
};

}  // namespace cellnet::engine
