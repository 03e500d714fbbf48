// SPDX-License-Identifier: Apache-2.0
// Copying an engine's state out and back in: what journal and resume need, kept apart from the firing cycle.
#include <cassert>

#include "cellnet/engine/engine.hpp"

namespace cellnet::engine {

bool EngineState::operator==(const EngineState& other) const {
  auto same_timeouts = [&] {
    if (timeouts.size() != other.timeouts.size()) return false;
    for (std::size_t i = 0; i < timeouts.size(); ++i) {
      const auto& a = timeouts[i];
      const auto& b = other.timeouts[i];
      if (a.at != b.at || a.place != b.place || a.command_seq != b.command_seq) return false;
    }
    return true;
  };
  return tokens == other.tokens && signals == other.signals && running_command == other.running_command &&
         round_robin == other.round_robin && firing_seq == other.firing_seq && command_seq == other.command_seq &&
         now == other.now && same_timeouts();
}

EngineState Engine::state() const {
  EngineState s;
  s.tokens = tokens_;
  s.signals = signals_;
  s.running_command = running_command_;
  s.timeouts.reserve(deadlines_.size());
  for (const auto& d : deadlines_) s.timeouts.push_back({d.at, d.place, d.command_seq});
  s.round_robin = round_robin_;
  s.firing_seq = firing_seq_;
  s.command_seq = command_seq_;
  s.now = now_;
  return s;
}

void Engine::restore(const EngineState& s) {
  assert(s.tokens.size() == tokens_.size() && s.signals.size() == signals_.size() &&
         s.running_command.size() == running_command_.size() && s.round_robin.size() == round_robin_.size());
  tokens_ = s.tokens;
  signals_ = s.signals;
  running_command_ = s.running_command;
  deadlines_.clear();
  for (const auto& t : s.timeouts) deadlines_.push_back(Deadline{t.at, t.place, t.command_seq});
  round_robin_ = s.round_robin;
  firing_seq_ = s.firing_seq;
  command_seq_ = s.command_seq;
  now_ = s.now;
  rng_.seed(net_->seed + firing_seq_);
  std::fill(chosen_.begin(), chosen_.end(), 0);
  std::fill(waiting_choice_.begin(), waiting_choice_.end(), 0);
  for (net::TransitionId t = 0; t < rows_.size(); ++t) enqueue(t);
  outbox_.clear();  // the initial marking's commands were never sent: the state's own are the ones that run
}

void Engine::start_command(net::PlaceId p) noexcept {
  assert(p < tokens_.size() && net_->place_action[p] >= 0 && tokens_[p] > 0 && running_command_[p] == 0);
  send_command(p);
}

}  // namespace cellnet::engine
