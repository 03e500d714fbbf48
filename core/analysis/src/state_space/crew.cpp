// SPDX-License-Identifier: Apache-2.0
#include "state_space/crew.hpp"

#include <chrono>

namespace cellnet::analysis::state_space {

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
  while (done_.load(std::memory_order_acquire) != parts) std::this_thread::yield();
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
    const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(100);
    while ((ticket_.load() >> 32) == seen && !stop_.load() && std::chrono::steady_clock::now() < spin_until) {
      std::this_thread::yield();
    }
    if ((ticket_.load() >> 32) == seen && !stop_.load()) {
      std::unique_lock lock(mutex_);
      sleepers_.fetch_add(1);
      wake_.wait(lock, [&] { return (ticket_.load() >> 32) != seen || stop_.load(); });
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
