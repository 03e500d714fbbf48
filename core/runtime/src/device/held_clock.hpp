// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cell's time as a held device or engine counts it: standing still while held (a controller of a split
// cell is lost), so that a hold neither moves a simulated robot on nor runs a command's timeout down.

#include <mutex>

namespace cellnet::runtime::detail {

class CellClock;

/// A cell clock that stops while held and goes on from where it stopped: now() is the cell clock less every
/// hold so far.
/// @note Any thread (a plugin asks the time from its own threads); hold/release take a mutex, never block long.
class HeldClock {
 public:
  /// Counts on `clock`, which must outlive it (it may be assigned anew: a resumed cell's clock).
  explicit HeldClock(const CellClock& clock) : clock_(clock) {}

  /// The cell clock's time less the time held; while held, the time the hold began.
  [[nodiscard]] double now() const;
  /// Stops the time; false (and nothing changes) when it is held already.
  bool hold();
  /// Lets the time go on from where it stopped; false when it was not held.
  bool release();
  /// Whether the time stands still now.
  [[nodiscard]] bool held() const;

 private:
  const CellClock& clock_;
  mutable std::mutex mutex_;
  bool held_ = false;
  double held_at_ = 0.0;     ///< the cell clock when the hold began
  double held_total_ = 0.0;  ///< cell seconds held in the holds that ended
};

}  // namespace cellnet::runtime::detail
