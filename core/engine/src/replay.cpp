// Replay of recorded inputs against a net: the engine alone, no devices, in the recorded order and batches.
#include "cellnet/engine/replay.hpp"

#include <algorithm>

namespace cellnet::engine {
namespace {

/// Collects the firings, named by the net that runs.
class FiringLog final : public EngineObserver {
 public:
  explicit FiringLog(ReplayResult& result) : result_(result) {}
  void follow(const net::CompiledNet& net) { net_ = &net; }
  void on_fire(const FiringEvent& e) override {
    result_.firings.push_back(net_->transition_ids[e.transition]);
    result_.firing_times.push_back(e.time);
  }

 private:
  ReplayResult& result_;
  const net::CompiledNet* net_ = nullptr;
};

}  // namespace

ReplayResult replay_inputs(std::shared_ptr<const net::CompiledNet> net, const std::vector<ReplayInput>& inputs,
                           std::uint64_t max_firings, const ReplayNetLoader& load) {
  ReplayResult result;
  FiringLog log(result);
  log.follow(*net);
  auto running = std::make_unique<Engine>(net);
  running->add_observer(&log);
  auto budget = [&] { return max_firings - std::min<std::uint64_t>(max_firings, result.firings.size()); };
  running->run(budget());
  std::size_t i = 0;
  while (i < inputs.size() && budget() > 0) {
    const std::uint64_t batch = inputs[i].batch;
    running->advance_time(inputs[i].time);
    for (; i < inputs.size() && inputs[i].batch == batch; ++i) {
      const ReplayInput& input = inputs[i];
      Engine& engine = *running;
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
        engine.remove_observer(&log);
        net = std::move(next_net);
        log.follow(*net);
        next->add_observer(&log);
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
    running->run(budget());
  }
  result.limit_reached = budget() == 0;
  return result;
}

}  // namespace cellnet::engine
