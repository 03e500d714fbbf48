// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet web`: the frames waiting for one WebSocket client, bounded so that a client that does not read
// never holds memory without bound nor slows anyone else.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace cellnet::cli {

/// A bounded first-in first-out queue of frames for one client. A frame that does not fit drops every frame
/// queued and marks the client behind: the deltas it missed are gone, so it gets a fresh snapshot once it has
/// caught up (see wants_snapshot()).
/// @note Not thread-safe: the server's one thread pushes and pops.
class ClientQueue {
 public:
  using Frame = std::shared_ptr<const std::string>;

  /// At most `max_frames` frames and `max_bytes` bytes wait at once.
  ClientQueue(std::size_t max_frames, std::size_t max_bytes);

  /// Queues a frame; false when the client is (now) behind and the frame was dropped.
  bool push(Frame frame);
  /// Queues a snapshot, which replaces whatever is queued and ends the client's being behind.
  void push_snapshot(Frame snapshot);
  /// True when nothing waits.
  [[nodiscard]] bool empty() const { return frames_.empty(); }
  /// The oldest frame; only when !empty().
  [[nodiscard]] const Frame& front() const { return frames_.front(); }
  /// Removes the oldest frame; only when !empty().
  void pop();
  /// True when the client fell behind and has read all it was sent before: time for its snapshot.
  [[nodiscard]] bool wants_snapshot() const { return behind_ && frames_.empty(); }
  /// True from an overflow until the next snapshot.
  [[nodiscard]] bool behind() const { return behind_; }
  /// Frames dropped so far.
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  /// Bytes waiting.
  [[nodiscard]] std::size_t bytes() const { return bytes_; }

 private:
  void clear();

  std::size_t max_frames_;
  std::size_t max_bytes_;
  std::deque<Frame> frames_;
  std::size_t bytes_ = 0;
  bool behind_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace cellnet::cli
