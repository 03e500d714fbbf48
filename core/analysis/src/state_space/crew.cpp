// SPDX-License-Identifier: Apache-2.0
#include "state_space/crew.hpp"

#include <chrono>

namespace cellnet::analysis::state_space {

Crew::Crew(unsigned threads) : claimed_(std::make_unique<std::atomic<std::uint64_t>[]>(threads)) {
  for (unsigned w = 0; w < threads; ++w) claimed_[w].store(0);
  others_.reserve(threads - 1);
  for (unsigned w = 1; w < threads; ++w) others_.emplace_back([this, w] { work(w); });
}

Crew::~Crew() {
  stop_.store(true);
  wake_sleepers();
  for (auto& t : others_) t.join();
}

void Crew::run_each(const std::function<void(std::size_t)>& job) { start(threads(), job, EACH); }

bool Crew::claim(std::size_t p, std::uint64_t round) {
  std::uint64_t last = claimed_[p].load(std::memory_order_relaxed);
  while (last < round) {
    if (claimed_[p].compare_exchange_weak(last, round, std::memory_order_acq_rel)) return true;
  }
  return false;
}

void Crew::run(std::size_t parts, const std::function<void(std::size_t)>& job) { start(parts, job, 0); }

void Crew::start(std::size_t parts, const std::function<void(std::size_t)>& job, std::uint32_t first) {
  job_.store(&job, std::memory_order_relaxed);
  parts_.store(parts, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  round_ += 1;
  ticket_.store((round_ << 32) | first);  // publishes the job: a taker reads it after it has seen this round
  wake_sleepers();
  take_parts(round_, 0);
  while (done_.load(std::memory_order_acquire) != parts) std::this_thread::yield();
}

void Crew::take_parts(std::uint64_t round, std::size_t self) {
  std::uint64_t ticket = ticket_.load(std::memory_order_acquire);
  if ((ticket >> 32) == round && (ticket & 0xFFFFFFFFU) == EACH) {
    // Read after the round was seen (acquire): the job is this round's while the round is open, and a claim for
    // `round` succeeds only while it is (every part of a closed round was claimed for it).
    const auto* job = job_.load(std::memory_order_relaxed);
    const std::size_t parts = threads();  // not parts_: a later round may have changed it already
    for (std::size_t i = 0; i < parts; ++i) {
      const std::size_t p = (self + i) % parts;
      if (!claim(p, round)) continue;
      (*job)(p);
      done_.fetch_add(1, std::memory_order_release);
    }
    return;
  }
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

void Crew::work(std::size_t self) {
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
    take_parts(seen, self);
  }
}

void Crew::wake_sleepers() {
  if (sleepers_.load() == 0) return;
  const std::lock_guard lock(mutex_);
  wake_.notify_all();
}

}  // namespace cellnet::analysis::state_space
