// SPDX-License-Identifier: Apache-2.0
#pragma once
// Address space reserved once and made writable from its start as it fills: what it holds never moves, so a
// buffer that grows copies nothing, and beyond its first 2 MiB huge pages back it (one page fault per 2 MiB).

#include <cstddef>
#include <cstdint>
#include <new>

namespace cellnet::analysis::state_space {

/// A transparent huge page, the unit large buffers are advised onto and made writable in.
inline constexpr std::size_t HUGE_PAGE = 2U * 1024U * 1024U;

/// A reservation of address space, inaccessible (so it costs no commit charge even under strict overcommit)
/// until ensure() makes its start writable; pages are backed only as they are written.
class ReservedBuffer {
 public:
  ReservedBuffer() = default;
  /// Reserves up to `wanted` bytes, at most the machine's memory (less when the system refuses that much;
  /// none at all is possible). Huge pages back it beyond its first 2 MiB, or from its start when
  /// `huge_from_start`: a 4 KiB page fault costs about as much as clearing a whole huge page on a virtual
  /// machine.
  explicit ReservedBuffer(std::size_t wanted, bool huge_from_start = false);
  ~ReservedBuffer();
  ReservedBuffer(const ReservedBuffer&) = delete;
  ReservedBuffer& operator=(const ReservedBuffer&) = delete;

  /// Makes bytes [0, bytes) writable; false when that passes the reservation or the system refuses.
  bool ensure(std::size_t bytes);
  [[nodiscard]] std::uint8_t* data() const { return base_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  std::uint8_t* mapping_ = nullptr;
  std::size_t mapped_ = 0;
  std::uint8_t* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t writable_ = 0;
  std::size_t page_ = 4096;  // mprotect's unit
  bool huge_from_start_ = false;
};

/// An array of trivially copyable T on a reservation of its own: grows without moving (reads through data()
/// stay valid) and is never shrunk. Throws std::bad_alloc when it cannot grow.
template <typename T>
class ReservedArray {
 public:
  /// `huge_from_start`: on huge pages from its start (for an array that soon holds megabytes).
  explicit ReservedArray(bool huge_from_start = false) : buffer_(std::size_t{1} << 46, huge_from_start) {}
  /// Room for `count` elements (new ones are zero).
  void ensure(std::size_t count) {
    if (count <= room_) return;
    if (!buffer_.ensure(count * sizeof(T))) throw std::bad_alloc{};
    room_ = count;
  }
  [[nodiscard]] T* data() const { return reinterpret_cast<T*>(buffer_.data()); }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }

 private:
  ReservedBuffer buffer_;
  std::size_t room_ = 0;
};

}  // namespace cellnet::analysis::state_space
