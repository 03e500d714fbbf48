// SPDX-License-Identifier: Apache-2.0
#include "state_space/reserved_buffer.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>

namespace cellnet::analysis::state_space {
namespace {

/// The least a buffer reserves, and its unit.
constexpr std::size_t MIN_RESERVE = 64U * HUGE_PAGE;

std::size_t round_up_reserve(std::size_t bytes) {
  return std::max(MIN_RESERVE, (bytes + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE);
}

}  // namespace

ReservedBuffer::ReservedBuffer(std::size_t wanted, bool huge_from_start) {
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
    huge_from_start_ = huge_from_start;
    // Unless asked, not the first huge page: a small buffer stays on 4 KiB pages.
    const std::size_t small = huge_from_start ? 0 : HUGE_PAGE;
    madvise(base_ + small, capacity_ - small, MADV_HUGEPAGE);
    return;
  }
}

ReservedBuffer::~ReservedBuffer() {
  if (mapping_ != nullptr) munmap(mapping_, mapped_);
}

bool ReservedBuffer::ensure(std::size_t bytes) {
  if (mapping_ == nullptr || bytes > capacity_) return false;
  if (bytes <= writable_) return true;
  // Past the first huge page, whole huge pages: a fault fills one only when all of it is writable.
  const std::size_t unit = bytes > HUGE_PAGE || huge_from_start_ ? HUGE_PAGE : page_;
  const std::size_t end = std::min(capacity_, (bytes + unit - 1) / unit * unit);
  if (mprotect(base_ + writable_, end - writable_, PROT_READ | PROT_WRITE) != 0) return false;
  writable_ = end;
  return true;
}

}  // namespace cellnet::analysis::state_space
