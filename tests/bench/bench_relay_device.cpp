// SPDX-License-Identifier: Apache-2.0
// The relay device of BM_GateToCommand: holds each command for `hold_s` wall seconds, stamps the time it
// emits the end status into the shared GateLog named by `log`, and, when it takes a command, records how long
// ago the other device emitted its end status: the supervisor's gate-to-command latency.
#include <span>
#include <string>

#include "cellnet/plugin/device.hpp"
#include "gate_log.hpp"

namespace {

class RelayDevice final : public cellnet::plugin::Device {
 public:
  using Device::Device;

  static std::span<const cellnet::plugin::ParamSpec> parameters() {
    using cellnet::plugin::ParamType;
    static const cellnet::plugin::ParamSpec table[] = {
        {.name = "log", .type = ParamType::STRING, .help = "the shm name of a GateLog the benchmark created"},
        {.name = "hold_s", .type = ParamType::SECONDS, .default_value = "0.001", .help = "wall seconds a command is held"},
    };
    return table;
  }

  bool configure(const cellnet::plugin::Params& params, std::string& error) override {
    const auto values = cellnet::plugin::read_params(parameters(), params, error);
    if (!values) return false;
    if (!values->has("log") || (log_ = cellnet::bench::map_gate_log(values->text("log"), false)) == nullptr) {
      error = "needs `log`, the shm name of a GateLog the benchmark created";
      return false;
    }
    hold_ns_ = static_cast<std::uint64_t>(values->number("hold_s") * 1e9);
    return true;
  }

  cellnet_result start(const cellnet::plugin::Command& command) override {
    const std::uint64_t now = cellnet::bench::monotonic_now_ns();
    if (const std::uint64_t emitted = log_->last_emit_ns.exchange(0); emitted != 0) {
      const std::uint64_t n = log_->count.load(std::memory_order_relaxed);
      if (n < cellnet::bench::gate_log_capacity) {
        log_->latency_ns[n] = now - emitted;
        log_->count.store(n + 1, std::memory_order_release);
      }
    }
    seq_ = command.seq;
    due_ns_ = now + hold_ns_;
    return CELLNET_OK;
  }

  cellnet_result step(double) override {
    if (seq_ != 0 && cellnet::bench::monotonic_now_ns() >= due_ns_) {
      const std::uint64_t seq = seq_;
      seq_ = 0;
      // Stamped before the status is pushed, so the ring's release carries it to the next device.
      log_->last_emit_ns.store(cellnet::bench::monotonic_now_ns());
      done(seq);
    }
    return CELLNET_OK;
  }

 private:
  cellnet::bench::GateLog* log_ = nullptr;
  std::uint64_t hold_ns_ = 1000000;
  std::uint64_t seq_ = 0;
  std::uint64_t due_ns_ = 0;
};

}  // namespace

CELLNET_REGISTER_DEVICE(RelayDevice, "bench_relay")
