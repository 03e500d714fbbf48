// SPDX-License-Identifier: Apache-2.0
// Replay of recorded inputs against a net: the engine alone, no devices, in the recorded order and batches.
#include "cellnet/engine/replay.hpp"

#include <algorithm>

#include "cellnet/base/overloaded.hpp"
#include "cellnet/engine/sample_feed.hpp"

namespace cellnet::engine {
namespace {

/// Collects the firings of `engine`'s outbox, named by its net, and empties it.
void record_firings(Engine& engine, ReplayResult& result) {
  const net::CompiledNet& net = engine.net();
  engine.drain(base::Overloaded{
      [&](const FiringEvent& fired) {
        result.firings.push_back(net.transition_ids[fired.transition]);
        result.firing_times.push_back(fired.time);
      },
      [](const auto&) {},
  });
}

/// Fires what `engine` can within `budget()`, draining the outbox as often as it fills.
template <class Budget>
void fire(Engine& engine, ReplayResult& result, const Budget& budget) {
  do {
    engine.run(budget());
    record_firings(engine, result);
  } while (engine.blocked_by_outbox() && budget() > 0);
}

/// A note (once per sample name) when a derived signal compares a value the record does not hold: the trace
/// keeps only the first values of a sample.
void note_missing_sample_values(const net::CompiledNet& net, const ReplayInput& input, ReplayResult& result) {
  const auto it = net.sample_index.find(input.name);
  if (it == net.sample_index.end()) return;
  for (const std::uint32_t entry : it->second) {
    if (net.samples[entry].index < input.values.size()) continue;
    const std::string note = "sample '" + input.name + "': the record holds " + std::to_string(input.values.size()) +
                             " of its values, a derived signal compares value " +
                             std::to_string(net.samples[entry].index) + "; that value stays as it was";
    if (std::find(result.notes.begin(), result.notes.end(), note) == result.notes.end()) result.notes.push_back(note);
  }
}

}  // namespace

ReplayResult replay_inputs(std::shared_ptr<const net::CompiledNet> net, const std::vector<ReplayInput>& inputs,
                           std::uint64_t max_firings, const ReplayNetLoader& load) {
  ReplayResult result;
  auto running = std::make_unique<Engine>(net);
  auto budget = [&] { return max_firings - std::min<std::uint64_t>(max_firings, result.firings.size()); };
  fire(*running, result, budget);
  std::size_t i = 0;
  while (i < inputs.size() && budget() > 0) {
    const std::uint64_t batch = inputs[i].batch;
    running->advance_time(inputs[i].time);
    for (; i < inputs.size() && inputs[i].batch == batch; ++i) {
      const ReplayInput& input = inputs[i];
      Engine& engine = *running;
      record_firings(engine, result);  // what the inputs so far raised: none of it fired, the outbox only fills
      if (input.kind == ReplayInput::Kind::RELOAD) {
        std::string error;
        std::shared_ptr<const net::CompiledNet> next_net = load ? load(input.name, error) : nullptr;
        if (!next_net) {
          result.notes.push_back("reload to " + input.name + " at " + std::to_string(input.time) + " s: " +
                                 (load ? error : "no net loader") + "; the replay stops there");
          result.limit_reached = false;
          return result;
        }
        auto next = std::make_unique<Engine>(next_net, engine);
        net = std::move(next_net);
        running = std::move(next);
        continue;
      }
      if (input.kind == ReplayInput::Kind::STATUS) {
        const auto place = net->find_place(input.name);
        if (place < 0 || !engine.report_status(static_cast<net::PlaceId>(place), input.status)) {
          result.notes.push_back("status of '" + input.name + "' at " + std::to_string(input.time) +
                                 " s: no command of that place was running; ignored");
        }
        continue;
      }
      if (input.kind == ReplayInput::Kind::CHOICE) {
        const auto t = net->find_transition(input.name);
        if (t < 0) {
          result.notes.push_back("choice of '" + input.name + "': not a transition of this net; ignored");
        } else {
          engine.choose(static_cast<net::TransitionId>(t));
        }
        continue;
      }
      if (input.kind == ReplayInput::Kind::SAMPLE) {
        feed_sample(engine, input.name, input.values);
        note_missing_sample_values(*net, input, result);
        continue;
      }
      const auto signal = net->find_signal(input.name);
      if (signal < 0) {
        result.notes.push_back("signal '" + input.name + "': not in this net; ignored");
        continue;
      }
      if (input.kind == ReplayInput::Kind::ACK) {
        engine.acknowledge(static_cast<net::SignalId>(signal));
      } else {
        engine.set_signal(static_cast<net::SignalId>(signal), input.value);
      }
    }
    fire(*running, result, budget);
  }
  result.limit_reached = budget() == 0;
  return result;
}

}  // namespace cellnet::engine
