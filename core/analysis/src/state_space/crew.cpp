// SPDX-License-Identifier: Apache-2.0
#include "state_space/crew.hpp"

#include <chrono>

namespace cellnet::analysis::state_space {
namespace {

/// Tells the processor this is a spin-wait (it stays this thread's: a yield would hand it to any other process
/// on a busy machine, and this thread would get it back only a time slice later, long after the round).
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

/// Spins (relax) until `done()` or for about `budget`; whether done.
template <typename Done>
bool spin_until(const Done& done, std::chrono::microseconds budget) {
  const auto until = std::chrono::steady_clock::now() + budget;
  while (true) {
    // The clock is read every 64 checks (it costs more than a check).
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
      relax();
    }
    if (std::chrono::steady_clock::now() >= until) return done();
  }
}

/// How long the calling thread spins for the last parts of a round before it yields its processor (to the
/// thread that holds a part, when the system has put it on this processor's queue).
constexpr std::chrono::microseconds ROUND_SPIN{50};
/// How long an idle thread spins for the next round before it sleeps: the calling thread's work between two
/// rounds of the search is shorter on the benchmark models.
constexpr std::chrono::microseconds IDLE_SPIN{200};

}  // namespace

Crew::Crew(unsigned threads) {
  others_.reserve(threads - 1);
  for (unsigned w = 1; w < threads; ++w) others_.emplace_back([this] { work(); });
}

Crew::~Crew() {
  stop_.store(true);
  wake_sleepers();
  for (auto& t : others_) t.join();
}

void Crew::run(std::size_t parts, const std::function<void(std::size_t)>& job) {
  job_.store(&job, std::memory_order_relaxed);
  parts_.store(parts, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  round_ += 1;
  ticket_.store(round_ << 32);  // publishes the job: a taker reads it after it has seen this round
  wake_sleepers();
  take_parts(round_);
  const auto all_done = [&] { return done_.load(std::memory_order_acquire) == parts; };
  if (spin_until(all_done, ROUND_SPIN)) return;
  while (!all_done()) std::this_thread::yield();
}

void Crew::take_parts(std::uint64_t round) {
  std::uint64_t ticket = ticket_.load(std::memory_order_acquire);
  while ((ticket >> 32) == round) {
    const std::size_t part = ticket & 0xFFFFFFFFU;
    // Read before the claim: a claim that succeeds proves the round was still open, so these were its own.
    const auto* job = job_.load(std::memory_order_relaxed);
    const std::size_t parts = parts_.load(std::memory_order_relaxed);
    if (part >= parts) return;
    if (!ticket_.compare_exchange_weak(ticket, ticket + 1, std::memory_order_acq_rel)) continue;
    (*job)(part);
    done_.fetch_add(1, std::memory_order_release);
    ticket = ticket_.load(std::memory_order_acquire);
  }
}

void Crew::work() {
  std::uint64_t seen = 0;
  while (true) {
    const auto called = [&] { return (ticket_.load() >> 32) != seen || stop_.load(); };
    if (!spin_until(called, IDLE_SPIN)) {
      std::unique_lock lock(mutex_);
      sleepers_.fetch_add(1);
      wake_.wait(lock, called);
      sleepers_.fetch_sub(1);
    }
    if (stop_.load()) return;
    seen = ticket_.load() >> 32;
    take_parts(seen);
  }
}

void Crew::wake_sleepers() {
  if (sleepers_.load() == 0) return;
  const std::lock_guard lock(mutex_);
  wake_.notify_all();
}

}  // namespace cellnet::analysis::state_space
