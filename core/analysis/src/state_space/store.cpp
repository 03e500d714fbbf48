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

/// The least an arena reserves, and its unit.
constexpr std::size_t MIN_RESERVE = 64U * HUGE_PAGE;

std::size_t round_up_reserve(std::size_t bytes) {
  return std::max(MIN_RESERVE, (bytes + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE);
}

}  // namespace

PageBuffer::PageBuffer(std::size_t bytes) : bytes_(backed_bytes(bytes)) {
  void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc{};
  if (bytes_ >= HUGE_PAGE) madvise(p, bytes_, MADV_HUGEPAGE);
  data_ = static_cast<std::uint8_t*>(p);
}

PageBuffer::~PageBuffer() {
  if (data_ != nullptr) munmap(data_, bytes_);
}

MarkingArena::MarkingArena(std::size_t wanted) {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (page > 0) page_ = static_cast<std::size_t>(page);
  if (pages > 0 && page > 0) {
    wanted = std::min(wanted, static_cast<std::size_t>(pages) * static_cast<std::size_t>(page));
  }
  for (std::size_t bytes = round_up_reserve(wanted); bytes >= MIN_RESERVE; bytes /= 2) {
    void* p = mmap(nullptr, bytes + HUGE_PAGE, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) continue;
    mapping_ = static_cast<std::uint8_t*>(p);
    mapped_ = bytes + HUGE_PAGE;
    base_ = mapping_ + (HUGE_PAGE - reinterpret_cast<std::uintptr_t>(mapping_) % HUGE_PAGE) % HUGE_PAGE;
    capacity_ = bytes;
    // Not the first huge page: a small net's few states stay on 4 KiB pages.
    madvise(base_ + HUGE_PAGE, capacity_ - HUGE_PAGE, MADV_HUGEPAGE);
    return;
  }
}

MarkingArena::~MarkingArena() {
  if (mapping_ != nullptr) munmap(mapping_, mapped_);
}

std::uint8_t* MarkingArena::take(std::size_t bytes) {
  if (mapping_ == nullptr || capacity_ - used_ < bytes + MARKING_SLACK) return nullptr;
  // Past the first huge page, whole huge pages: a fault fills one only when all of it is writable.
  const std::size_t unit = used_ + bytes + MARKING_SLACK > HUGE_PAGE ? HUGE_PAGE : page_;
  const std::size_t end = std::min(capacity_, (used_ + bytes + MARKING_SLACK + unit - 1) / unit * unit);
  if (end > writable_) {
    if (mprotect(base_ + writable_, end - writable_, PROT_READ | PROT_WRITE) != 0) return nullptr;
    writable_ = end;
  }
  std::uint8_t* p = base_ + used_;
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
      id_mask_(id_bits >= 32 ? UINT32_MAX : (1U << id_bits) - 1) {}

std::size_t StateSpace::Store::bytes() const {
  const std::size_t chunk = std::size_t{CHUNK_STATES} * stride_;
  const std::size_t in_arena = chunks_.size() - spare_chunks_.size();
  const std::size_t written = std::min<std::size_t>(size_ * stride_, in_arena * chunk);
  // About what is backed: at most 2 MiB too many when the system gives no huge pages.
  return state_space::backed_bytes(written) + spare_chunks_.size() * chunk + slots_ * sizeof(std::uint32_t);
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
  begin_refile(slots, id_bits);
  refile_part(0, size_, false);
  end_refile();
}

void StateSpace::Store::begin_refile(std::size_t slots, std::uint32_t id_bits) {
  next_table_ = state_space::PageBuffer(slots * sizeof(std::uint32_t));
  next_slots_ = slots;
  next_id_bits_ = id_bits;
}

void StateSpace::Store::refile_part(std::uint64_t first, std::uint64_t last, bool concurrent) {
  const std::uint32_t id_mask = next_id_bits_ >= 32 ? UINT32_MAX : (1U << next_id_bits_) - 1;
  auto* bigger = reinterpret_cast<std::uint32_t*>(next_table_.data());
  const std::size_t mask = next_slots_ - 1;
  // Each state's slot is prefetched AHEAD states before it is placed: the random writes into the new table
  // then overlap instead of waiting one after the other.
  constexpr std::uint64_t AHEAD = 64;
  std::uint64_t hashes[AHEAD];
  auto hash_of = [&](std::uint64_t s) {
    const std::uint64_t h = hash(at(static_cast<StateId>(s)));
    __builtin_prefetch(&bigger[h & mask], 1);
    hashes[s % AHEAD] = h;
  };
  for (std::uint64_t s = first; s < std::min(first + AHEAD, last); ++s) hash_of(s);
  for (std::uint64_t s = first; s < last; ++s) {
    const std::uint64_t h = hashes[s % AHEAD];
    if (s + AHEAD < last) hash_of(s + AHEAD);
    claim(bigger, mask, h & mask, (static_cast<std::uint32_t>(h >> 32) & ~id_mask) | static_cast<std::uint32_t>(s + 1),
          concurrent);
  }
}

void StateSpace::Store::end_refile() {
  table_ = std::move(next_table_);
  next_table_ = state_space::PageBuffer();
  slots_ = next_slots_;
  mask_ = next_slots_ - 1;
  id_bits_ = next_id_bits_;
  id_mask_ = id_bits_ >= 32 ? UINT32_MAX : (1U << id_bits_) - 1;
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
