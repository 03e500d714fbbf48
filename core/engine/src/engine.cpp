// SPDX-License-Identifier: Apache-2.0
// The firing cycle: event-driven re-testing, arbitration, commands, statuses and timeouts.
#include "cellnet/engine/engine.hpp"

#include <algorithm>
#include <cassert>

#include "cellnet/net/derived_signal.hpp"

namespace cellnet::engine {
namespace {

/// The enabling rule's view of the engine's signals: whether a signal gate has the value a transition wants.
struct SignalValues {
  const std::vector<std::uint8_t>& values;
  bool operator()(const net::CompiledGate& gate, bool wanted) const { return (values[gate.index] != 0) == wanted; }
};

}  // namespace

const char* to_string(Blocker::Kind kind) {
  switch (kind) {
    case Blocker::Kind::INPUT_EMPTY:
      return "input_empty";
    case Blocker::Kind::READ_EMPTY:
      return "read_empty";
    case Blocker::Kind::OUTPUT_FULL:
      return "output_full";
    case Blocker::Kind::PERMISSIVE_FALSE:
      return "permissive_false";
    case Blocker::Kind::INHIBITIVE_TRUE:
      return "inhibitive_true";
    case Blocker::Kind::WAITING_COMMAND:
      return "waiting_command";
    case Blocker::Kind::FORCED:
      return "forced";
    case Blocker::Kind::CHOICE_PENDING:
      return "choice_pending";
  }
  return "unknown";
}

std::vector<net::PlaceId> commands_of_firing(std::span<const EngineEvent> after) {
  std::vector<net::PlaceId> out;
  for (const auto& event : after) {
    if (std::holds_alternative<FiringEvent>(event)) break;
    if (const auto* command = std::get_if<CommandEvent>(&event)) out.push_back(command->place);
  }
  return out;
}

Engine::Engine(std::shared_ptr<const net::CompiledNet> net) : net_(std::move(net)), rng_(net_->seed) {
  build_tables();
  const net::CompiledNet& c = *net_;
  tokens_ = c.initial;
  refresh_all_derived();  // `not hand.slip` holds before any signal arrives
  // Action places marked at the start send their command as soon as the engine runs.
  for (net::PlaceId p = 0; p < c.place_count(); ++p) {
    if (c.place_action[p] >= 0 && tokens_[p] > 0) {
      send_command(p);  // in the outbox: the caller sends it once it drains
    }
  }
}

Engine::Engine(std::shared_ptr<const net::CompiledNet> net, const Engine& previous)
    : net_(std::move(net)), rng_(net_->seed) {
  build_tables();
  const net::CompiledNet& c = *net_;
  const net::CompiledNet& old = *previous.net_;
  now_ = previous.now_;
  firing_seq_ = previous.firing_seq_;
  command_seq_ = previous.command_seq_;  // seqs stay unique, so a late status of an old command cannot match
  for (net::SignalId s = 0; s < c.signals.size(); ++s) {
    const auto o = old.find_signal(c.signals[s].name);
    if (o < 0) continue;
    signals_[s] = previous.signals_[static_cast<std::size_t>(o)];
    forced_[s] = previous.forced_[static_cast<std::size_t>(o)];
    held_[s] = previous.held_[static_cast<std::size_t>(o)];
  }
  for (std::uint32_t i = 0; i < c.samples.size(); ++i) {
    const auto it = old.sample_index.find(c.samples[i].name);
    if (it == old.sample_index.end()) continue;
    for (const std::uint32_t o : it->second) {
      if (old.samples[o].index == c.samples[i].index) samples_[i] = previous.samples_[o];
    }
  }
  refresh_all_derived();  // the new net's expressions over the values carried over
  // An operator's choice not yet fired stays made (the conflict itself is found again on the first step).
  for (net::TransitionId t = 0; t < c.transition_count(); ++t) {
    const auto o = old.find_transition(c.transition_ids[t]);
    if (o >= 0) chosen_[t] = previous.chosen_[static_cast<std::size_t>(o)];
  }
  tokens_ = c.initial;
  for (net::PlaceId p = 0; p < c.place_count(); ++p) {
    const auto o = old.find_place(c.place_ids[p]);
    if (o < 0) continue;
    const auto op = static_cast<net::PlaceId>(o);
    tokens_[p] = previous.tokens_[op];
    if (c.place_action[p] < 0 || tokens_[p] == 0) continue;
    if (old.place_action[op] < 0) {
      send_command(p);  // newly an action place: its subtask starts now
      continue;
    }
    // The same action place: its command (running or ended) is the one the new net waits on.
    running_command_[p] = previous.running_command_[op];
    // A command the old engine sent whose event was not drained yet (a reload before its first drain) still
    // must reach its device.
    for (const auto& event : previous.outbox_.events()) {
      const auto* command = std::get_if<CommandEvent>(&event);
      if (command != nullptr && command->place == op && command->command_seq == running_command_[p]) {
        emit(CommandEvent{p, static_cast<std::uint32_t>(c.place_action[p]), command->command_seq, now_});
      }
    }
    const auto& action = c.actions[static_cast<std::size_t>(c.place_action[p])];
    for (const auto& d : previous.deadlines_) {
      if (d.place == op && d.command_seq == running_command_[p] && action.timeout_s) {
        deadlines_.push_back(Deadline{d.at, p, d.command_seq});
      }
    }
  }
}

void Engine::build_tables() {
  const net::CompiledNet& c = *net_;
  const std::size_t nt = c.transition_count();
  const std::size_t np = c.place_count();
  rows_.reserve(nt);
  std::size_t widest_conflict = 1;
  for (net::TransitionId t = 0; t < nt; ++t) {
    Row r{};
    auto push_arcs = [&](const std::vector<net::WeightedPlace>& arcs) { arcs_.insert(arcs_.end(), arcs.begin(), arcs.end()); };
    r.in = static_cast<std::uint32_t>(arcs_.size());
    push_arcs(c.inputs[t]);
    r.read = static_cast<std::uint32_t>(arcs_.size());
    push_arcs(c.reads[t]);
    r.out = static_cast<std::uint32_t>(arcs_.size());
    push_arcs(c.outputs[t]);
    r.arcs_end = static_cast<std::uint32_t>(arcs_.size());
    r.perm = static_cast<std::uint32_t>(gates_.size());
    gates_.insert(gates_.end(), c.permissive[t].begin(), c.permissive[t].end());
    r.inhib = static_cast<std::uint32_t>(gates_.size());
    gates_.insert(gates_.end(), c.inhibitive[t].begin(), c.inhibitive[t].end());
    r.gates_end = static_cast<std::uint32_t>(gates_.size());
    rows_.push_back(r);
    std::size_t conflict = 1;
    for (const auto& a : c.inputs[t]) conflict += c.place_consumers[a.place].size();
    widest_conflict = std::max(widest_conflict, conflict);
  }
  auto flatten = [np](const std::vector<std::vector<net::TransitionId>>& lists, std::vector<std::uint32_t>& begin,
                      std::vector<net::TransitionId>& flat) {
    begin.reserve(np + 1);
    for (const auto& list : lists) {
      begin.push_back(static_cast<std::uint32_t>(flat.size()));
      flat.insert(flat.end(), list.begin(), list.end());
    }
    begin.push_back(static_cast<std::uint32_t>(flat.size()));
  };
  flatten(c.place_touches, touch_begin_, touch_list_);
  flatten(c.place_consumers, consumer_begin_, consumer_list_);
  for (const auto& action : c.actions) {
    alarm_signal_.push_back(action.alarm.empty() ? -1 : c.find_signal(action.alarm));
  }
  done_signal_.assign(np, UINT32_MAX);
  for (net::PlaceId p : c.action_place) done_signal_[p] = static_cast<net::SignalId>(c.find_signal("done:" + c.place_ids[p]));
  signals_.assign(c.signals.size(), 0);
  forced_.assign(c.signals.size(), 0);
  held_.assign(c.signals.size(), 0);
  samples_.assign(c.samples.size(), 0.0);
  queued_.assign(nt, 0);
  queue_.assign(std::max<std::size_t>(nt, 1), 0);
  chosen_.assign(nt, 0);
  breakpoint_.assign(nt, 0);
  waiting_choice_.assign(nt, 0);
  round_robin_.assign(np, UINT32_MAX);
  running_command_.assign(np, 0);
  scratch_.reserve(widest_conflict);
  deadlines_.reserve(c.actions.size());
  for (net::TransitionId t = 0; t < nt; ++t) {
    enqueue(t);
    firing_room_ = std::max(firing_room_, firing_events(c, t));
  }
  // Room for several of the busiest firings, for one input of each kind with what it raises (an advance of the
  // clock may time out every running command: a signal and an alarm each), for the commands of the initial
  // marking, and a margin: needs_drain() asks for a drain once half of it is used.
  const std::size_t actions = c.action_place.size();
  const std::size_t capacity = 2 * (4 * firing_room_ + 5 * actions + c.signals.size() + 256);
  outbox_ = EngineOutbox(capacity);
}

std::size_t Engine::firing_events(const net::CompiledNet& net, net::TransitionId t) noexcept {
  std::size_t events = 2;  // the firing, and a hold at a breakpoint before it
  for (const auto& a : net.inputs[t]) events += net.place_action[a.place] >= 0 ? 1 : 0;   // done:P lowered
  for (const auto& a : net.outputs[t]) events += net.place_action[a.place] >= 0 ? 3 : 0;  // done:P, failed:P, command
  events += 2 * net.derived.size();  // each status signal lowered may flip a derived signal that reads it
  return events;
}

void Engine::enqueue(net::TransitionId t) noexcept {
  if (queued_[t]) return;
  queued_[t] = 1;
  std::size_t slot = queue_head_ + queue_size_;
  if (slot >= queue_.size()) slot -= queue_.size();
  queue_[slot] = t;
  ++queue_size_;
}

void Engine::enqueue_front(net::TransitionId t) noexcept {
  if (queued_[t]) return;
  queued_[t] = 1;
  queue_head_ = queue_head_ == 0 ? queue_.size() - 1 : queue_head_ - 1;
  queue_[queue_head_] = t;
  ++queue_size_;
}

void Engine::set_breakpoint(net::TransitionId t, bool armed) noexcept {
  if (t >= breakpoint_.size() || (breakpoint_[t] != 0) == armed) return;
  breakpoint_[t] = armed ? 1 : 0;
  if (armed) {
    ++breakpoints_armed_;
  } else {
    --breakpoints_armed_;
  }
}

bool Engine::resume() noexcept {
  if (held_transition_ < 0) return false;
  const auto t = static_cast<net::TransitionId>(held_transition_);
  held_transition_ = -1;
  pass_once_ = t;
  emit(HoldEvent{t, false, now_});
  return true;
}

bool Engine::hits_breakpoint(net::TransitionId t) noexcept {
  if (!breakpoint_[t]) return false;
  if (pass_once_ == static_cast<std::int64_t>(t)) {
    pass_once_ = -1;
    return false;
  }
  held_transition_ = t;
  emit(HoldEvent{t, true, now_});
  return true;
}

bool Engine::set_mirror(net::PlaceId place, std::uint32_t tokens) noexcept {
  assert(place < tokens_.size());
  if (tokens_[place] == tokens) return false;
  tokens_[place] = tokens;
  touch_place(place);
  return true;
}

void Engine::touch_place(net::PlaceId p) noexcept {
  for (std::uint32_t i = touch_begin_[p]; i < touch_begin_[p + 1]; ++i) enqueue(touch_list_[i]);
}

void Engine::change_signal(net::SignalId s, bool value) noexcept {
  const std::uint8_t v = value ? 1 : 0;
  if (forced_[s]) {
    held_[s] = v;  // applied on release
    return;
  }
  apply_signal(s, v);
}

void Engine::apply_signal(net::SignalId s, std::uint8_t v) noexcept {
  if (signals_[s] == v) return;
  signals_[s] = v;
  for (net::TransitionId t : net_->signal_touches[s]) enqueue(t);
  emit(SignalEvent{s, v != 0, now_});
  for (const std::uint32_t d : net_->signal_readers[s]) refresh_derived(d);
}

void Engine::refresh_derived(std::uint32_t d) noexcept {
  const net::DerivedSignal& derived = net_->derived[d];
  change_signal(derived.signal, net::evaluate_derived(derived.expression, signals_, samples_));
}

void Engine::refresh_all_derived() noexcept {
  for (std::uint32_t d = 0; d < net_->derived.size(); ++d) refresh_derived(d);
}

bool Engine::set_sample(std::uint32_t sample, double value) noexcept {
  if (sample >= samples_.size() || samples_[sample] == value) return false;
  samples_[sample] = value;
  for (const std::uint32_t d : net_->sample_readers[sample]) refresh_derived(d);
  return true;
}

void Engine::force(net::SignalId signal, bool value) noexcept {
  if (signal >= signals_.size()) return;
  if (!forced_[signal]) {
    held_[signal] = signals_[signal];
    forced_[signal] = 1;
  }
  apply_signal(signal, value ? 1 : 0);
  emit(ForceEvent{signal, true, signals_[signal] != 0, now_});
}

bool Engine::release(net::SignalId signal) noexcept {
  if (signal >= signals_.size() || !forced_[signal]) return false;
  forced_[signal] = 0;
  apply_signal(signal, held_[signal]);
  emit(ForceEvent{signal, false, signals_[signal] != 0, now_});
  return true;
}

bool Engine::enabled(net::TransitionId t) const noexcept {
  return net::enabled(arcs_of(t), tokens_, net_->capacity,
                      SignalValues{signals_});
}

net::TransitionId Engine::arbitrate(net::TransitionId t, bool& wait) noexcept {
  const net::CompiledNet& c = *net_;
  const Row& r = rows_[t];
  scratch_.clear();
  scratch_.push_back(t);
  for (std::uint32_t i = r.in; i < r.read; ++i) {
    const net::PlaceId p = arcs_[i].place;
    for (std::uint32_t k = consumer_begin_[p]; k < consumer_begin_[p + 1]; ++k) {
      const net::TransitionId u = consumer_list_[k];
      if (u != t && std::find(scratch_.begin(), scratch_.end(), u) == scratch_.end() && enabled(u)) {
        scratch_.push_back(u);
      }
    }
  }
  if (scratch_.size() == 1) return t;
  int top = c.priority[t];
  for (net::TransitionId u : scratch_) top = std::max(top, c.priority[u]);
  scratch_.erase(std::remove_if(scratch_.begin(), scratch_.end(), [&](net::TransitionId u) { return c.priority[u] != top; }),
                 scratch_.end());
  std::sort(scratch_.begin(), scratch_.end());
  if (scratch_.size() == 1) return scratch_.front();
  switch (c.policy) {
    case net::Policy::FIRST:
      return scratch_.front();
    case net::Policy::ROUND_ROBIN: {
      // The rotation lives on the first consumed place, so every member of the conflict sees the same one.
      const net::PlaceId anchor = r.in < r.read ? arcs_[r.in].place : 0;
      const net::TransitionId last = round_robin_[anchor];
      auto next = std::upper_bound(scratch_.begin(), scratch_.end(), last);
      const net::TransitionId winner = (last == UINT32_MAX || next == scratch_.end()) ? scratch_.front() : *next;
      round_robin_[anchor] = winner;
      return winner;
    }
    case net::Policy::RANDOM:
      return scratch_[rng_() % scratch_.size()];
    case net::Policy::EXTERNAL:
      for (net::TransitionId u : scratch_) {
        if (chosen_[u]) {
          chosen_[u] = 0;
          for (net::TransitionId v : scratch_) waiting_choice_[v] = 0;
          return u;
        }
      }
      for (net::TransitionId u : scratch_) waiting_choice_[u] = 1;
      wait = true;
      return t;
  }
  return t;
}

void Engine::fire(net::TransitionId t) noexcept {
  const Row& r = rows_[t];
  const net::CompiledNet& c = *net_;
  for (std::uint32_t i = r.in; i < r.read; ++i) {
    const net::PlaceId p = arcs_[i].place;
    tokens_[p] -= arcs_[i].weight;
    if (tokens_[p] == 0 && c.place_action[p] >= 0) end_command(p);
    touch_place(p);
  }
  for (std::uint32_t i = r.out; i < r.arcs_end; ++i) {
    const net::PlaceId p = arcs_[i].place;
    tokens_[p] += arcs_[i].weight;
    touch_place(p);
  }
  // A choice is spent by the firing it chose (or by the transition firing alone once its rivals left).
  chosen_[t] = 0;
  waiting_choice_[t] = 0;
  ++firing_seq_;
  emit(FiringEvent{t, firing_seq_, now_});
  // Commands go out after the firing that caused them, so a trace reads in causal order.
  for (std::uint32_t i = r.out; i < r.arcs_end; ++i) {
    const net::PlaceId p = arcs_[i].place;
    if (c.place_action[p] >= 0 && tokens_[p] == arcs_[i].weight) send_command(p);
  }
}

void Engine::send_command(net::PlaceId p) noexcept {
  const net::CompiledNet& c = *net_;
  const auto action = static_cast<std::uint32_t>(c.place_action[p]);
  running_command_[p] = ++command_seq_;
  change_signal(done_signal_[p], false);
  change_signal(done_signal_[p] + 1, false);  // failed:P follows done:P (compile adds them in order)
  if (c.actions[action].timeout_s) {
    deadlines_.push_back(Deadline{now_ + *c.actions[action].timeout_s, p, command_seq_});
  }
  emit(CommandEvent{p, action, command_seq_, now_});
}

void Engine::end_command(net::PlaceId p) noexcept {
  // The place was emptied (its output transition fired, or an alarm transition took the token):
  // a status still to come belongs to no command, and the next visit must wait for a new one.
  running_command_[p] = 0;
  change_signal(done_signal_[p], false);
  deadlines_.erase(std::remove_if(deadlines_.begin(), deadlines_.end(), [&](const Deadline& d) { return d.place == p; }),
                   deadlines_.end());
}

bool Engine::report_status(net::PlaceId place, CommandStatus status, std::uint64_t command_seq) noexcept {
  if (place >= running_command_.size() || running_command_[place] == 0) return false;
  if (command_seq != 0 && running_command_[place] != command_seq) return false;
  const std::uint64_t ended = running_command_[place];
  running_command_[place] = 0;
  deadlines_.erase(
      std::remove_if(deadlines_.begin(), deadlines_.end(), [&](const Deadline& d) { return d.place == place; }),
      deadlines_.end());
  // Before what it causes, so a trace reads in causal order.
  emit(StatusEvent{place, ended, status, now_});
  const net::SignalId done = done_signal_[place];
  if (status == CommandStatus::DONE) {
    change_signal(done, true);
  } else {
    raise_alarm(done + 1, place);
  }
  return true;
}

void Engine::raise_alarm(net::SignalId alarm, net::PlaceId place) noexcept {
  change_signal(alarm, true);
  emit(AlarmEvent{alarm, place, now_});
}

bool Engine::set_signal(net::SignalId signal, bool value) noexcept {
  if (signal >= signals_.size() || net_->is_derived(signal)) return false;
  if (forced_[signal]) {
    held_[signal] = value ? 1 : 0;  // the force wins until release; the write is kept for then
    return false;
  }
  if ((signals_[signal] != 0) == value) return false;
  change_signal(signal, value);
  return true;
}

void Engine::choose(net::TransitionId transition) noexcept {
  if (transition >= chosen_.size()) return;
  chosen_[transition] = 1;
  enqueue(transition);
}

bool Engine::acknowledge(net::SignalId alarm) noexcept {
  if (alarm >= signals_.size() || signals_[alarm] == 0) return false;
  change_signal(alarm, false);
  return true;
}

void Engine::advance_time(double now) noexcept {
  if (now > now_) now_ = now;
  for (std::size_t i = 0; i < deadlines_.size();) {
    const Deadline d = deadlines_[i];
    if (d.at > now_) {
      ++i;
      continue;
    }
    deadlines_.erase(deadlines_.begin() + static_cast<std::ptrdiff_t>(i));
    if (running_command_[d.place] != d.command_seq) continue;
    const auto action = static_cast<std::size_t>(net_->place_action[d.place]);
    if (alarm_signal_[action] >= 0) raise_alarm(static_cast<net::SignalId>(alarm_signal_[action]), d.place);
  }
}

double Engine::next_deadline() const noexcept {
  double best = -1;
  for (const auto& d : deadlines_) {
    if (best < 0 || d.at < best) best = d.at;
  }
  return best < 0 ? -1 : std::max(0.0, best - now_);
}

bool Engine::step() noexcept {
  blocked_by_outbox_ = false;
  if (held_transition_ >= 0) return false;
  if (outbox_.room() < firing_room_) {
    // Firing now could lose what it does: the caller drains first.
    blocked_by_outbox_ = queue_size_ > 0;
    return false;
  }
  while (queue_size_ > 0) {
    const net::TransitionId t = queue_[queue_head_];
    if (++queue_head_ == queue_.size()) queue_head_ = 0;
    --queue_size_;
    queued_[t] = 0;
    if (!enabled(t)) continue;
    bool wait = false;
    const net::TransitionId winner = arbitrate(t, wait);
    if (wait) continue;
    if (breakpoints_armed_ != 0 && hits_breakpoint(winner)) {
      // Put the tested transition back first in line, so that after the resume the same arbitration runs
      // and the firing order is the one the cell would have had without the breakpoint.
      enqueue_front(t);
      return false;
    }
    fire(winner);
    if (winner != t) enqueue(t);
    return true;
  }
  return false;
}

std::uint64_t Engine::run(std::uint64_t max_firings) noexcept {
  std::uint64_t fired = 0;
  while (fired < max_firings && step()) ++fired;
  return fired;
}

bool Engine::quiescent() const noexcept {
  if (held_transition_ >= 0) return false;  // held before a firing: there is work, waiting for the operator
  if (queue_size_ == 0) return true;
  for (std::size_t i = 0; i < queue_size_; ++i) {
    std::size_t slot = queue_head_ + i;
    if (slot >= queue_.size()) slot -= queue_.size();
    const net::TransitionId t = queue_[slot];
    if (enabled(t) && !waiting_choice_[t]) return false;
  }
  return true;
}

std::vector<net::TransitionId> Engine::pending_choices() const {
  std::vector<net::TransitionId> out;
  for (net::TransitionId t = 0; t < waiting_choice_.size(); ++t) {
    if (waiting_choice_[t] && enabled(t)) out.push_back(t);
  }
  return out;
}

std::int64_t Engine::place_of_command(std::uint64_t command_seq) const noexcept {
  if (command_seq == 0) return -1;
  for (net::PlaceId p : net_->action_place) {
    if (running_command_[p] == command_seq) return p;
  }
  return -1;
}

bool Engine::any_command_running() const noexcept {
  return std::any_of(net_->action_place.begin(), net_->action_place.end(),
                     [this](net::PlaceId p) { return running_command_[p] != 0; });
}

std::vector<net::PlaceId> Engine::running_commands() const {
  std::vector<net::PlaceId> out;
  for (net::PlaceId p = 0; p < running_command_.size(); ++p) {
    if (running_command_[p] != 0) out.push_back(p);
  }
  return out;
}

std::vector<Blocker> Engine::why(net::TransitionId t) const {
  const net::CompiledNet& c = *net_;
  const net::TransitionArcs arcs = arcs_of(t);
  std::vector<Blocker> out;
  auto gate_name = [&](const net::CompiledGate& g) {
    return g.kind == net::GateKind::PLACE ? "place:" + c.place_ids[g.index] : c.signals[g.index].name;
  };
  auto forced_gate = [&](const net::CompiledGate& g) { return g.kind != net::GateKind::PLACE && forced_[g.index] != 0; };
  auto release_hint = [&](const net::CompiledGate& g) {
    return std::string(" (held there by a force: it is ") + (held_[g.index] ? "true" : "false") +
           " underneath; `cellnet signal CELL " + c.signals[g.index].name + " --release` ends the force)";
  };
  auto short_of = [&](Blocker::Kind kind, const char* what, const net::WeightedPlace& a) {
    out.push_back(Blocker{kind, a.place,
                          std::string(what) + " place '" + c.place_ids[a.place] + "' holds " +
                              std::to_string(tokens_[a.place]) + " of the " + std::to_string(a.weight) +
                              " token(s) it needs"});
  };
  auto permissive_false = [&](const net::CompiledGate& g) {
    std::string text = "permissive gate '" + gate_name(g) + "' is false";
    if (forced_gate(g)) {
      out.push_back(Blocker{Blocker::Kind::FORCED, g.index, text + release_hint(g)});
    } else if (g.kind == net::GateKind::DONE && running_command_[c.signals[g.index].place] != 0) {
      const net::PlaceId p = c.signals[g.index].place;
      const auto& action = c.actions[static_cast<std::size_t>(c.place_action[p])];
      out.push_back(Blocker{Blocker::Kind::WAITING_COMMAND, p,
                            text + " (waiting for the command of '" + c.place_ids[p] + "' to end: " + action.command +
                                " on device '" + action.device + "')"});
    } else {
      out.push_back(Blocker{Blocker::Kind::PERMISSIVE_FALSE, g.index, text});
    }
  };
  auto inhibitive_true = [&](const net::CompiledGate& g) {
    const std::string text = "inhibitive gate '" + gate_name(g) + "' is true";
    out.push_back(Blocker{forced_gate(g) ? Blocker::Kind::FORCED : Blocker::Kind::INHIBITIVE_TRUE, g.index,
                          forced_gate(g) ? text + release_hint(g) : text});
  };
  // Every clause that refuses, in the rule's order: inputs, reads, outputs, permissive, inhibitive gates.
  net::each_refusal(
      arcs, tokens_, c.capacity, SignalValues{signals_},
      [&](net::Clause clause, std::uint32_t i) {
        switch (clause) {
          case net::Clause::INPUT_SHORT:
            short_of(Blocker::Kind::INPUT_EMPTY, "input", arcs.inputs[i]);
            break;
          case net::Clause::READ_SHORT:
            short_of(Blocker::Kind::READ_EMPTY, "read", arcs.reads[i]);
            break;
          case net::Clause::OUTPUT_FULL: {
            const net::PlaceId p = arcs.outputs[i].place;
            out.push_back(Blocker{Blocker::Kind::OUTPUT_FULL, p,
                                  "output place '" + c.place_ids[p] + "' is full (" + std::to_string(tokens_[p]) +
                                      " of " + std::to_string(c.capacity[p]) + ")"});
            break;
          }
          case net::Clause::PERMISSIVE_FALSE:
            permissive_false(arcs.permissive[i]);
            break;
          case net::Clause::INHIBITIVE_TRUE:
            inhibitive_true(arcs.inhibitive[i]);
            break;
        }
        return true;
      });
  if (out.empty() && waiting_choice_[t]) {
    out.push_back(Blocker{Blocker::Kind::CHOICE_PENDING, t,
                          "enabled, in conflict under external arbitration: waiting for the upper level's choice (`cellnet "
                          "choose CELL " + c.transition_ids[t] + "`)"});
  }
  return out;
}

}  // namespace cellnet::engine
