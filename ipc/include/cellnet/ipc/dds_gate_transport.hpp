// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The gate messages of a split cell over Eclipse Cyclone DDS, so its controllers can run on several
/// machines (issue 15). Cyclone's headers stay inside src/: this header names no DDS type. Its code is in
/// libcellnet_ipc_dds.so (dds_library.hpp), which the runtime loads only when a cell uses DDS.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/ipc/dds_settings.hpp"
#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc {

/// The project's default Cyclone configuration: the loopback interface only, no multicast, unicast discovery
/// of the participants on this machine, so no DDS packet leaves it.
const std::string& dds_loopback_config();

/// A cell's or a controller's name as a part of a DDS topic name, which allows no '-': '-' is written "_h" and
/// '_' "__", so two names never give the same topic.
std::string dds_topic_name_part(std::string_view name);
/// The DDS topic that carries the gate messages to `controller` of `cell`: `cellnet/CELL/gates/CONTROLLER`.
std::string dds_gate_topic(std::string_view cell, std::string_view controller);
/// The DDS topic whose writer stands for `controller` being alive: `cellnet/CELL/alive/CONTROLLER`.
std::string dds_alive_topic(std::string_view cell, std::string_view controller);

/// Gate messages over DDS: one topic per receiving controller (reliable, keep-all, volatile), written by
/// every other controller; one presence topic per controller (reliable, transient-local, keep-last 1, with
/// automatic liveliness of `lease`) that says it is up and tells the others when it is lost. An update waits
/// in this process until its receiver has said it is ready (its reader matched every other controller's
/// writer), so none is written before the receiver can take it, and none is dropped: a write DDS refuses
/// (its history full) waits here for the next flush(), behind every later update. A controller found lost is
/// written nothing until it says ready again (a new `ready` sample; from a restarted run, with its new gate
/// reader matched); it is then reported by take_rejoined(), so the sender sends it every gate again.
class DdsGateTransport final : public GateTransport {
 public:
  /// Joins `settings.domain` as controller `me` of `controllers` of `cell`; `wake` is called (on a DDS
  /// thread) when an update arrives, so the engine's wait ends.
  /// @note Blocks only to create the DDS entities (no wait for the others).
  static Result<std::unique_ptr<DdsGateTransport>> open(std::string_view cell, std::vector<std::string> controllers,
                                                        std::size_t me, const DdsSettings& settings,
                                                        std::function<void()> wake);
  /// The same, with the engine doorbell of this controller's own segment (segment_name(cell, controller)) as
  /// `wake`; the segment must exist.
  static Result<std::unique_ptr<DdsGateTransport>> open_for_part(std::string_view cell,
                                                                 std::vector<std::string> controllers, std::size_t me,
                                                                 const DdsSettings& settings);

  ~DdsGateTransport() override;
  DdsGateTransport(const DdsGateTransport&) = delete;
  DdsGateTransport& operator=(const DdsGateTransport&) = delete;

  void send(std::size_t to, const GateUpdate& update) override;
  bool flush() override;
  bool receive(GateUpdate& update) override;
  [[nodiscard]] bool pending() const override;
  /// Updates written to each other controller's present run since we took its `ready` (what its run before
  /// did not get is lost with it), so that the sums balance across a controller killed and resumed.
  [[nodiscard]] std::uint64_t sent() const override;
  /// Updates taken that the present run of their sender wrote for this run.
  [[nodiscard]] std::uint64_t received() const override;
  /// Also marks each lost controller not ready: nothing more is written to it until it says ready again.
  std::vector<std::string> take_lost() override;
  std::vector<std::size_t> take_rejoined() override;

  /// True once controller `to` has said it is ready and this controller's writer to it is matched.
  [[nodiscard]] bool ready(std::size_t to);

  struct Entities;

 private:
  DdsGateTransport(std::string cell, std::vector<std::string> controllers, std::size_t me);
  bool write(std::size_t to, const GateUpdate& update);
  [[nodiscard]] std::vector<std::uint64_t> matched_readers(std::size_t to) const;
  void forget_lost(std::size_t peer);
  void announce_when_ready();
  void on_data();
  void on_liveliness(std::size_t peer, std::uint32_t not_alive_change);
  /// One update taken from the gate topic, with where it came from.
  struct Inbound {
    GateUpdate update;
    std::uint32_t from = 0;
    std::uint64_t from_run = 0;
    std::uint64_t to_run = 0;
  };
  /// Counts `in` as received when it passed between its sender's present run and ours.
  void count_received(const Inbound& in);
  /// What we took from one controller's run: a newer run's first update retires the one before.
  struct SenderRun {
    std::uint64_t run = 0;
    std::uint64_t received = 0;
    std::vector<std::uint64_t> retired;  ///< its runs before (a late update of one is not counted)
  };
  friend struct DdsCallbacks;

  std::string cell_;
  std::vector<std::string> controllers_;
  std::size_t me_;
  std::unique_ptr<Entities> dds_;
  std::vector<bool> ready_;  ///< per controller: it said ready, and our writer to it matched
  std::vector<bool> was_lost_;  ///< per controller: lost, and not ready again since
  /// Per controller: the DDS handle of the presence writer whose `ready` we took last (its run).
  std::vector<std::uint64_t> presence_writer_;
  /// Per controller: the source time of the `ready` sample taken as its last sign of being up (a newer one from
  /// the same writer is its `ready` anew after a cut).
  std::vector<std::int64_t> presence_stamp_;
  /// Per lost controller: the gate readers of it our writer had matched when it was lost (a restarted one's
  /// new reader is none of them).
  std::vector<std::vector<std::uint64_t>> stale_readers_;
  std::vector<std::size_t> rejoined_;  ///< ready again after it was lost, not yet taken
  bool announced_ = false;
  std::deque<std::pair<std::size_t, GateUpdate>> waiting_;
  std::uint64_t run_;                    ///< this process's run, drawn at open
  std::vector<std::uint64_t> peer_run_;  ///< per controller: the run of its `ready` taken last (0: none yet)
  std::vector<std::uint64_t> sent_to_;   ///< per controller: written to its run peer_run_
  std::vector<SenderRun> from_;          ///< per controller
  // Filled by the DDS listener thread, emptied by the engine thread.
  mutable std::mutex inbox_mutex_;
  std::deque<Inbound> inbox_;
  std::atomic<std::size_t> inbox_size_{0};
  std::vector<std::string> lost_;  ///< guarded by inbox_mutex_
};

}  // namespace cellnet::ipc
