// SPDX-License-Identifier: Apache-2.0
#pragma once
// The threads of the parallel state-space search: one job cut into parts, taken by whichever thread is free.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace cellnet::analysis::state_space {

/// Threads that share the parts of a job: run(parts, job) calls job(i) once for each i in [0, parts), on whichever
/// thread takes it first (the calling thread too), and returns when every part is done. A thread the system has
/// not scheduled holds up no one unless it is inside a part: the others take the parts it would have. Idle threads
/// wait for the next round spinning (yielding the processor) for 100 microseconds, which on an idle machine
/// covers the calling thread's work between two rounds, and then sleep: on a busy machine a thread that spins
/// longer only spends the share of processor time it needs when the round comes (measured: with 5 ms of
/// spinning, the other thread did 3 % of the parts at load 13; sleeping, about 30 %). The destructor stops
/// and joins the others.
class Crew {
 public:
  /// Starts threads - 1 threads beside the calling one (threads at least 1).
  explicit Crew(unsigned threads);
  ~Crew();
  Crew(const Crew&) = delete;
  Crew& operator=(const Crew&) = delete;

  /// The threads, the calling one included.
  [[nodiscard]] std::size_t threads() const { return others_.size() + 1; }
  /// Runs job(i) for every i in [0, parts) (fewer than 2^32) on the crew's threads; blocks until all are done.
  /// @note Called from one thread only.
  void run(std::size_t parts, const std::function<void(std::size_t)>& job);
  /// Runs job(i) for each thread i (the calling thread is 0), on that thread when it comes in time, else on
  /// another once that one's own part is done: a part whose data stays in one processor's cache from round to
  /// round. @note Called from one thread only.
  void run_each(const std::function<void(std::size_t)>& job);

 private:
  /// In a ticket's low half: the round is run_each's (no part is taken by number).
  static constexpr std::uint32_t EACH = 0xFFFFFFFFU;
  /// Publishes a round of `parts` parts whose first ticket is `first` (EACH for run_each) and takes part in it.
  void start(std::size_t parts, const std::function<void(std::size_t)>& job, std::uint32_t first);
  /// Takes and runs parts of round `round` until none is left (or a later round has begun); thread `self` first
  /// takes its own in a round of run_each.
  void take_parts(std::uint64_t round, std::size_t self);
  /// Whether this thread takes part p of run_each's round `round` (no other thread has).
  bool claim(std::size_t p, std::uint64_t round);
  /// Thread `self` of the crew: waits for each round and takes its parts until stopped.
  void work(std::size_t self);
  /// Wakes the threads that sleep (sequentially consistent with their check of the ticket: none is missed).
  void wake_sleepers();

  std::atomic<std::uint64_t> ticket_{0};  ///< round << 32 | the next part to take
  std::atomic<const std::function<void(std::size_t)>*> job_{nullptr};
  std::atomic<std::size_t> parts_{0};
  std::unique_ptr<std::atomic<std::uint64_t>[]> claimed_;  ///< per part of run_each: the last round that took it
  std::atomic<std::size_t> done_{0};
  std::uint64_t round_ = 0;  ///< the calling thread's
  std::atomic<bool> stop_{false};
  std::atomic<unsigned> sleepers_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<std::thread> others_;
};

}  // namespace cellnet::analysis::state_space
