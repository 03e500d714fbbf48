// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The gate-signal seam between the controllers of a split cell (paper Fig. 10, 11): each controller
/// sends the gates it owns (its places' marks, its devices' signals) to the controllers that read them.
///
/// GateTransport is the interface a controller's supervisor uses; ShmGateTransport carries the messages
/// through lock-free rings in one shared memory board per cell; DdsGateTransport (dds_gate_transport.hpp)
/// carries them over Cyclone DDS between machines.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc {

/// One gate's new value: `link` numbers the gate in the split plan that both ends compute alike.
struct GateUpdate {
  std::uint32_t link = 0;
  std::uint32_t value = 0;  ///< 0 false, 1 true
};

/// Sends the gates this controller owns and receives the ones it reads.
class GateTransport {
 public:
  virtual ~GateTransport() = default;
  /// Queues `update` for controller `to` (an index of the split plan). Never drops: an update that does not
  /// fit now goes out on a later flush().
  virtual void send(std::size_t to, const GateUpdate& update) = 0;
  /// Retries what send() could not deliver yet; true when nothing is left waiting.
  virtual bool flush() = 0;
  /// Takes the next update sent to this controller; false when none waits.
  virtual bool receive(GateUpdate& update) = 0;
  /// True when an update waits (the engine's wake-up test: cheap, no system call).
  [[nodiscard]] virtual bool pending() const = 0;
  /// Updates sent and received so far: with every controller idle, equal sums mean nothing is in flight.
  [[nodiscard]] virtual std::uint64_t sent() const = 0;
  [[nodiscard]] virtual std::uint64_t received() const = 0;
  /// The controllers found lost since the last call (their liveliness lapsed: killed, or cut off); a
  /// transport of one machine finds none (the launcher sees its processes end).
  virtual std::vector<std::string> take_lost() { return {}; }
  /// The controllers (indices of the split plan) that are back since the last call after they were lost
  /// (restarted with --resume, or reachable again after a cut): what was written to them meanwhile may never
  /// have arrived, so the sender sends them every gate's value again. A transport of one machine has none.
  virtual std::vector<std::size_t> take_rejoined() { return {}; }
};

/// Most controllers one cell can be split into.
inline constexpr std::size_t max_controllers = 8;

/// The shared memory object holding a split cell's gate rings, `cellnet-gates.<cell>` (in /dev/shm).
std::string gate_board_name(std::string_view cell);

/// Gate rings in shared memory: one single-producer single-consumer ring per ordered pair of controllers. After a
/// push it rings the receiver's engine doorbell (in the receiver's cell segment), so a waiting supervisor wakes.
class ShmGateTransport final : public GateTransport {
 public:
  /// Makes the board of `cell` for `controllers` controllers, replacing a left-over one (the split launcher).
  static Result<bool> create_board(std::string_view cell, std::size_t controllers);
  /// Removes the board's name (the split launcher, at the end); true when it existed.
  static bool remove_board(std::string_view cell) noexcept;
  /// Maps the board as controller `me` of `controllers`, whose segments are named segment_name(cell, name).
  static Result<std::unique_ptr<ShmGateTransport>> open(std::string_view cell, std::vector<std::string> controllers,
                                                        std::size_t me);

  ~ShmGateTransport() override;
  ShmGateTransport(const ShmGateTransport&) = delete;
  ShmGateTransport& operator=(const ShmGateTransport&) = delete;

  void send(std::size_t to, const GateUpdate& update) override;
  bool flush() override;
  bool receive(GateUpdate& update) override;
  [[nodiscard]] bool pending() const override;
  [[nodiscard]] std::uint64_t sent() const override { return sent_; }
  [[nodiscard]] std::uint64_t received() const override { return received_; }

  struct Board;

 private:
  struct Peer;
  ShmGateTransport(std::string cell, std::vector<std::string> controllers, std::size_t me, Board* board);
  bool push(std::size_t to, const GateUpdate& update);
  void wake(std::size_t to);

  std::string cell_;
  std::vector<std::string> controllers_;
  std::size_t me_;
  Board* board_;
  std::vector<std::unique_ptr<Peer>> peers_;
  std::deque<std::pair<std::size_t, GateUpdate>> waiting_;
  std::uint64_t sent_ = 0;
  std::uint64_t received_ = 0;
};

}  // namespace cellnet::ipc
