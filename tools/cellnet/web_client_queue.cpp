// SPDX-License-Identifier: Apache-2.0
#include "web_client_queue.hpp"

#include <cassert>

namespace cellnet::cli {

ClientQueue::ClientQueue(std::size_t max_frames, std::size_t max_bytes)
    : max_frames_(max_frames), max_bytes_(max_bytes) {
  assert(max_frames_ > 0 && max_bytes_ > 0);
}

bool ClientQueue::push(Frame frame) {
  assert(frame);
  if (behind_) {
    ++dropped_;
    return false;
  }
  if (frames_.size() + 1 > max_frames_ || bytes_ + frame->size() > max_bytes_) {
    dropped_ += frames_.size() + 1;
    clear();
    behind_ = true;
    return false;
  }
  bytes_ += frame->size();
  frames_.push_back(std::move(frame));
  return true;
}

void ClientQueue::push_snapshot(Frame snapshot) {
  assert(snapshot);
  dropped_ += frames_.size();
  clear();
  behind_ = false;
  bytes_ = snapshot->size();
  frames_.push_back(std::move(snapshot));
}

void ClientQueue::pop() {
  assert(!frames_.empty());
  bytes_ -= frames_.front()->size();
  frames_.pop_front();
}

void ClientQueue::clear() {
  frames_.clear();
  bytes_ = 0;
}

}  // namespace cellnet::cli
