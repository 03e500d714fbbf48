// SPDX-License-Identifier: Apache-2.0
// Discrete-event token game: script and random events in simulated time around one Engine.
#include "cellnet/engine/simulator.hpp"

#include <cmath>

#include "cellnet/base/overloaded.hpp"
#include "cellnet/engine/sample_feed.hpp"

namespace cellnet::engine {

Simulator::Simulator(std::shared_ptr<const net::CompiledNet> net, SimScript script, SimOptions options)
    : net_(net),
      script_(std::move(script)),
      options_(options),
      engine_(std::move(net)),
      trigger_counts_(script_.triggers.size(), 0),
      rng_(options.seed.value_or(0)) {
  for (std::size_t i = 0; i < script_.timed.size(); ++i) {
    schedule(Event{script_.timed[i].at, 0, Event::Kind::TIMED, i, 0, 0, CommandStatus::DONE});
  }
  if (options_.random) {
    for (net::SignalId s = 0; s < net_->signals.size(); ++s) {
      if (net_->signals[s].kind != net::GateKind::SIGNAL) continue;
      std::exponential_distribution<double> gap(1.0);
      schedule(Event{gap(rng_), 0, Event::Kind::RANDOM_TOGGLE, s, 0, 0, CommandStatus::DONE});
    }
  }
}

Simulator::~Simulator() = default;

void Simulator::add_observer(SimObserver* observer) { observers_.push_back(observer); }

void Simulator::schedule(Event e) {
  e.order = ++order_;
  events_.push(e);
}

void Simulator::drain() {
  engine_.drain(base::Overloaded{
      [this](const FiringEvent& e) {
        ++summary_.firings;
        for (auto* o : observers_) o->on_fire(e);
      },
      [this](const CommandEvent& e) {
        for (auto* o : observers_) o->on_command(e);
        on_command(e);
      },
      [this](const SignalEvent& e) {
        for (auto* o : observers_) o->on_signal(e);
      },
      [this](const AlarmEvent& e) {
        ++summary_.alarms;
        for (auto* o : observers_) o->on_alarm(e);
      },
      [this](const HoldEvent& e) {
        for (auto* o : observers_) o->on_hold(e);
      },
      [](const StatusEvent&) {},  // told by report(), after what the status raised
      [](const ForceEvent&) {},
  });
}

std::uint64_t Simulator::fire(std::uint64_t max_firings) {
  drain();
  std::uint64_t fired = 0;
  while (fired < max_firings && engine_.step()) {
    ++fired;
    drain();
  }
  return fired;
}

void Simulator::report(net::PlaceId place, CommandStatus status, std::uint64_t command_seq) {
  if (!engine_.report_status(place, status, command_seq)) return;
  drain();
  for (auto* o : observers_) o->on_status(place, status, engine_.now());
}

void Simulator::on_command(const CommandEvent& e) {
  ++summary_.commands;
  const net::ActionBinding& a = net_->actions[e.action];
  ++summary_.commands_per_device[a.device];
  const std::string& place = net_->place_ids[e.place];
  for (std::size_t i = 0; i < script_.triggers.size(); ++i) {
    const auto& t = script_.triggers[i];
    if (t.pattern.match(a.device, a.command, place) < 0) continue;
    ++trigger_counts_[i];
    if (t.nth == 0 || t.nth == trigger_counts_[i]) {
      engine_.set_signal(static_cast<net::SignalId>(net_->find_signal(t.signal)), t.set);
    }
  }
  const AutoStatus* best = nullptr;
  int best_rank = -1;
  for (const auto& rule : script_.autos) {
    const int rank = rule.pattern.match(a.device, a.command, place);
    if (rank > best_rank) {
      best_rank = rank;
      best = &rule;
    }
  }
  if (best != nullptr) {
    if (best->delay) schedule(Event{e.time + *best->delay, 0, Event::Kind::STATUS, 0, e.place, e.command_seq, best->status});
  } else if (options_.random) {
    std::uniform_real_distribution<double> duration(0.1, 2.0);
    schedule(Event{e.time + duration(rng_), 0, Event::Kind::STATUS, 0, e.place, e.command_seq, CommandStatus::DONE});
  }
}

void Simulator::apply(const Event& e) {
  switch (e.kind) {
    case Event::Kind::TIMED: {
      const TimedAction& a = script_.timed[e.index];
      switch (a.kind) {
        case TimedAction::Kind::SET:
        case TimedAction::Kind::CLEAR:
          engine_.set_signal(static_cast<net::SignalId>(net_->find_signal(a.name)), a.kind == TimedAction::Kind::SET);
          break;
        case TimedAction::Kind::CHOOSE:
          engine_.choose(static_cast<net::TransitionId>(net_->find_transition(a.name)));
          break;
        case TimedAction::Kind::ACK:
          engine_.acknowledge(static_cast<net::SignalId>(net_->find_signal(a.name)));
          break;
        case TimedAction::Kind::STATUS:
          report(static_cast<net::PlaceId>(net_->find_place(a.name)), a.status, 0);
          break;
        case TimedAction::Kind::SAMPLE:
          feed_sample(engine_, a.name, a.values);
          break;
      }
      break;
    }
    case Event::Kind::STATUS: {
      // Only the command that scheduled this status may end; a later visit of the place sent a new one.
      report(e.place, e.status, e.command_seq);
      break;
    }
    case Event::Kind::RANDOM_TOGGLE: {
      const auto s = static_cast<net::SignalId>(e.index);
      engine_.set_signal(s, !engine_.signal(s));
      std::exponential_distribution<double> gap(1.0);
      schedule(Event{e.at + gap(rng_), 0, Event::Kind::RANDOM_TOGGLE, e.index, 0, 0, CommandStatus::DONE});
      break;
    }
  }
}

SimSummary Simulator::run() {
  auto budget = [&] { return options_.max_firings - std::min(options_.max_firings, summary_.firings); };
  // Random signals never run out; a net that no toggle can move any more is stalled, not busy.
  constexpr std::uint64_t STALL_EVENTS = 500;
  std::uint64_t events_since_firing = 0;
  summary_.stop_reason = "quiescent";
  fire(budget());
  while (summary_.firings < options_.max_firings) {
    double next = -1;
    if (!events_.empty()) next = events_.top().at;
    const double deadline = engine_.next_deadline();
    if (deadline >= 0 && (next < 0 || engine_.now() + deadline < next)) next = engine_.now() + deadline;
    if (next < 0) break;
    if (next > options_.max_time) {
      summary_.stop_reason = "time limit";
      break;
    }
    engine_.advance_time(next);
    drain();
    while (!events_.empty() && events_.top().at <= next) {
      const Event e = events_.top();
      events_.pop();
      apply(e);
      drain();
      ++events_since_firing;
    }
    if (fire(budget()) > 0) events_since_firing = 0;
    if (options_.random && events_since_firing >= STALL_EVENTS) {
      summary_.stop_reason = "stalled";
      summary_.stop_detail = "no firing in the last " + std::to_string(STALL_EVENTS) + " random events";
      break;
    }
  }
  if (summary_.firings >= options_.max_firings) summary_.stop_reason = "step limit";
  if (summary_.stop_reason == "quiescent") {
    // Say what the net is waiting for, so a deadlock, a pending choice and a finished task read differently.
    std::string waiting;
    for (net::TransitionId t : engine_.pending_choices()) waiting += (waiting.empty() ? "" : ", ") + net_->transition_ids[t];
    std::string running;
    for (net::PlaceId p : engine_.running_commands()) running += (running.empty() ? "" : ", ") + net_->place_ids[p];
    if (!waiting.empty()) summary_.stop_detail = "waiting for an operator choice among " + waiting;
    if (!running.empty()) {
      summary_.stop_detail += (summary_.stop_detail.empty() ? "" : "; ") + std::string("commands that never ended: ") + running;
    }
    if (summary_.stop_detail.empty()) summary_.stop_detail = "no transition enabled, nothing scheduled";
  }
  summary_.end_time = engine_.now();
  summary_.final_marking.assign(engine_.marking().begin(), engine_.marking().end());
  return summary_;
}

}  // namespace cellnet::engine
