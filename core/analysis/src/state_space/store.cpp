// SPDX-License-Identifier: Apache-2.0
// The packed marking store's memory (mmap, huge pages, a reserved arena) and its slow paths: growing the table,
// adding a chunk, the Zobrist tables. Also what StateSpace answers from the store alone.
#include "state_space/store.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <new>

namespace cellnet::analysis {
namespace state_space {
namespace {

/// `bytes` rounded up to what the kernel backs them with: whole 4 KiB pages up to one huge page, whole huge pages
/// beyond (where the memory is advised to be on them).
std::size_t backed_bytes(std::size_t bytes) {
  const std::size_t unit = bytes > HUGE_PAGE ? HUGE_PAGE : 4096;
  return (bytes + unit - 1) / unit * unit;
}

}  // namespace

std::uint32_t id_mask_of(std::uint32_t id_bits) { return id_bits >= 32 ? UINT32_MAX : (1U << id_bits) - 1; }

PageBuffer::PageBuffer(std::size_t bytes) : bytes_(backed_bytes(bytes)) {
  void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc{};
  if (bytes_ >= HUGE_PAGE) madvise(p, bytes_, MADV_HUGEPAGE);
  data_ = static_cast<std::uint8_t*>(p);
}

PageBuffer::~PageBuffer() {
  if (data_ != nullptr) munmap(data_, bytes_);
}

std::uint8_t* MarkingArena::take(std::size_t bytes) {
  if (!buffer_.ensure(used_ + bytes + MARKING_SLACK)) return nullptr;
  std::uint8_t* p = buffer_.data() + used_;
  used_ += bytes;
  return p;
}

}  // namespace state_space

using state_space::CHUNK_STATES;

StateSpace::Store::Store(std::uint32_t stride, std::uint32_t id_bits)
    : stride_(stride == 0 ? 1 : stride),
      arena_(std::size_t{MAX_STATES} * stride_),
      table_(1024 * sizeof(std::uint32_t)),
      slots_(1024),
      mask_(1023),
      id_bits_(id_bits),
      id_mask_(state_space::id_mask_of(id_bits)) {}

StateSpace::Store& StateSpace::Store::add_part() {
  if (split_ == nullptr) split_ = std::make_unique<Split>();
  split_->parts.push_back(std::make_unique<Store>(stride_));
  split_->parts.back()->hash_like(*this);
  return *split_->parts.back();
}

void StateSpace::Store::reserve(std::uint64_t more) {
  if (split_ != nullptr) {
    split_->part.ensure(size_ + more);
    split_->local.ensure(size_ + more);
    return;
  }
  while (((size_ + more + CHUNK_STATES - 1) >> state_space::CHUNK_SHIFT) > chunks_.size()) add_chunk();
}

std::size_t StateSpace::Store::bytes() const {
  const std::size_t chunk = std::size_t{CHUNK_STATES} * stride_;
  const std::size_t in_arena = chunks_.size() - spare_chunks_.size();
  const std::size_t written = std::min<std::size_t>(size_ * stride_, in_arena * chunk);
  // About what is backed: at most 2 MiB too many when the system gives no huge pages.
  std::size_t split = 0;
  if (split_ != nullptr) {
    split = size_ * (sizeof(std::uint8_t) + sizeof(StateId));
    for (const auto& part : split_->parts) split += part->bytes();
  }
  return state_space::backed_bytes(written) + spare_chunks_.size() * chunk + slots_ * sizeof(std::uint32_t) + split;
}

void StateSpace::Store::use_zobrist(std::vector<std::uint64_t> keys) {
  zobrist_ = std::move(keys);
  // Per byte position, the hash of each of its 256 values (2 KiB per byte: only for up to 512 places).
  if (stride_ > 64) return;
  byte_keys_.assign(std::size_t{stride_} * 256, 0);
  for (std::uint32_t i = 0; i < stride_; ++i) {
    for (std::uint32_t v = 1; v < 256; ++v) {
      const std::uint32_t low = v & (v - 1);  // v without its lowest bit: already computed
      byte_keys_[i * 256 + v] =
          byte_keys_[i * 256 + low] ^ zobrist_[i * 8 + static_cast<std::uint32_t>(__builtin_ctz(v))];
    }
  }
}

void StateSpace::Store::add_chunk() {
  const std::size_t bytes = std::size_t{CHUNK_STATES} * stride_;
  std::uint8_t* chunk = arena_.take(bytes);
  if (chunk == nullptr) chunk = spare_chunks_.emplace_back(bytes + state_space::MARKING_SLACK).data();
  chunks_.push_back(chunk);
}

void StateSpace::Store::refile(std::size_t slots, std::uint32_t id_bits) {
  state_space::PageBuffer bigger_table(slots * sizeof(std::uint32_t));
  const std::uint32_t id_mask = state_space::id_mask_of(id_bits);
  auto* bigger = reinterpret_cast<std::uint32_t*>(bigger_table.data());
  const std::size_t mask = slots - 1;
  // Each state's slot is prefetched AHEAD states before it is placed: the random writes into the new table
  // then overlap instead of waiting one after the other.
  constexpr std::uint64_t AHEAD = 64;
  std::uint64_t hashes[AHEAD];
  auto hash_of = [&](std::uint64_t s) {
    const std::uint64_t h = hash(own_at(static_cast<StateId>(s)));
    __builtin_prefetch(&bigger[h & mask], 1);
    hashes[s % AHEAD] = h;
  };
  for (std::uint64_t s = 0; s < std::min(AHEAD, size_); ++s) hash_of(s);
  for (std::uint64_t s = 0; s < size_; ++s) {
    const std::uint64_t h = hashes[s % AHEAD];
    if (s + AHEAD < size_) hash_of(s + AHEAD);
    std::size_t slot = h & mask;
    while (bigger[slot] != 0) slot = (slot + 1) & mask;
    bigger[slot] = (static_cast<std::uint32_t>(h >> 32) & ~id_mask) | static_cast<std::uint32_t>(s + 1);
  }
  table_ = std::move(bigger_table);
  slots_ = slots;
  mask_ = slots - 1;
  id_bits_ = id_bits;
  id_mask_ = id_mask;
}

StateSpace::StateSpace() = default;
StateSpace::~StateSpace() = default;
StateSpace::StateSpace(StateSpace&&) noexcept = default;
StateSpace& StateSpace::operator=(StateSpace&&) noexcept = default;

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::NONE:
      return "";
    case StopReason::MAX_STATES:
      return "max-states";
    case StopReason::MAX_MEMORY:
      return "max-memory";
    case StopReason::TIME_LIMIT:
      return "time-limit";
    case StopReason::INTERRUPTED:
      return "interrupted";
    case StopReason::ANSWERED:
      return "answered";
    case StopReason::STATE_NUMBERS:
      return "state-numbers";
    case StopReason::UNBOUNDED:
      return "unbounded";
  }
  return "";
}

std::size_t resident_bytes() {
  // statm's second field: resident pages. A read of /proc costs microseconds; callers keep it off hot loops.
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long size = 0;
  unsigned long resident = 0;
  const int got = std::fscanf(f, "%lu %lu", &size, &resident);
  std::fclose(f);
  const long page = sysconf(_SC_PAGESIZE);
  if (got != 2 || page <= 0) return 0;
  return static_cast<std::size_t>(resident) * static_cast<std::size_t>(page);
}

std::uint64_t StateSpace::state_count() const { return store_ ? store_->size() : 0; }
std::size_t StateSpace::store_bytes() const { return store_ ? store_->bytes() : 0; }

void StateSpace::marking(StateId state, std::vector<std::uint32_t>& out) const {
  out.assign(places_, 0);
  const std::uint8_t* bytes = store_->at(state);
  if (bit_store_) {
    for (std::uint32_t p = 0; p < places_; ++p) out[p] = (bytes[p / 8] >> (p % 8)) & 1U;
  } else {
    std::memcpy(out.data(), bytes, std::size_t{places_} * sizeof(std::uint32_t));
  }
}

std::vector<net::TransitionId> StateSpace::witness(StateId state) const {
  std::vector<net::TransitionId> out;
  if (parent_.empty()) return out;
  while (state != 0) {
    out.push_back(parent_transition_[state]);
    state = parent_[state];
  }
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace cellnet::analysis
