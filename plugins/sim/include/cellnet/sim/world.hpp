// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The simulated work cell that every simulation backend shares: the parts at the machining station,
/// in the hand, on the mobile robot's tray and at the depository, and the mobile robot's pose.
///
/// The world lives in its own POSIX shared memory object, `/dev/shm/cellnet-world.CELL`, so devices hosted in
/// different processes (`mode: process`) see one world, and it outlives a crashed supervisor as a real
/// cell's parts would. The supervisor removes it on a fresh start (not on `--resume`). A real backend
/// never touches it: this is physics, not control.

#include <cstdint>
#include <map>
#include <string>

#include "cellnet/plugin/device.hpp"

namespace cellnet::sim {

/// Where a part is.
enum class PartState : std::uint32_t {
  AT_STATION = 0,  ///< on the machining station's table, where the camera sees it
  IN_HAND = 1,     ///< held by the arm's hand
  ON_MOBILE = 2,   ///< on the mobile robot's tray
  DELIVERED = 3,   ///< unloaded at the depository
  DROPPED = 4,     ///< slipped from the hand (a fault scenario)
};

/// One part: a rectangular block lying on the station table.
struct Part {
  std::uint32_t id = 0;  ///< 1, 2, ... in the order they were placed
  PartState state = PartState::AT_STATION;
  double x_mm = 0;       ///< centre on the table, station frame (x right, y away from the camera's top edge)
  double y_mm = 0;
  double angle_deg = 0;  ///< the long edge's angle from +x towards +y, in [0, 180)
  double length_mm = 0;  ///< long edge
  double width_mm = 0;   ///< short edge
};

/// A pose on the floor.
struct FloorPose {
  double x_mm = 0;
  double y_mm = 0;
  double theta_rad = 0;
};

/// Largest number of parts a world holds.
inline constexpr std::size_t max_parts = 64;
/// The station table, in mm: the area the camera sees and parts are placed on.
inline constexpr double table_width_mm = 400;
inline constexpr double table_depth_mm = 300;

/// The arm's hand as the world knows it: written by whichever device moves or drives it (arm, hand), so a
/// `hand` device sees where the `arm` device put the fingers. Poses in the station table's frame.
struct HandWorld {
  std::uint32_t tool_known = 0;      ///< 1 once an arm has written the tool pose
  std::uint32_t held_part = 0;       ///< id of the part between the fingers, 0 for none
  double tool_x_mm = 0;              ///< fingertips, table frame (z above the table surface)
  double tool_y_mm = 0;
  double tool_z_mm = 1000;
  double tool_yaw_deg = 0;           ///< the fingers' planes from the table's +x towards +y
  double up_acceleration_mm_s2 = 0;  ///< the tool's vertical acceleration
  double surface_below_mm = 1e6;     ///< height of the fingertips above the surface under them
  std::uint32_t surface_kind = 0;    ///< what that surface is: 0 floor, 1 station table, 2 mobile tray
  std::uint32_t reserved = 0;
  double grip_offset_mm = 0;         ///< how far the held part's bottom is below the fingertips
  double opening_mm = 0;
  double force_n = 0;
  double slip = 0;                   ///< the slippage signal (HandModel::slip)
};

/// The mobile robot's on-board pose estimate: the robot's own memory, not physics, kept in the world because
/// every endpoint of the robot (trajectory, tracking) simulates the same one robot.
struct MobileEstimateWorld {
  std::uint32_t valid = 0;      ///< 0 until the robot first estimated its pose (it starts where it stands)
  std::uint32_t reserved = 0;
  double state[4] = {};         ///< x mm, y mm, theta rad, the gyro's drift rad/s
  double covariance[16] = {};   ///< row-major
};

/// Height of every part (the world's blocks are all alike).
inline constexpr double part_height_mm = 20;

/// Everything the simulated world holds. Trivially copyable: it lives in shared memory.
struct WorldState {
  std::uint32_t part_count = 0;
  Part parts[max_parts];
  FloorPose mobile;               ///< the mobile robot's true pose
  std::uint32_t delivered = 0;    ///< parts unloaded at the depository
  std::uint32_t dropped = 0;      ///< parts that slipped from the hand
  std::uint32_t feeder_parts = 0; ///< raw parts waiting at the machining station's feeder (`world.feeder_parts`)
  std::uint32_t machined = 0;     ///< parts the machine finished and put on the station table
  HandWorld hand;                 ///< the arm's hand (appended for the arm and hand devices)
  MobileEstimateWorld mobile_estimate;  ///< the mobile robot's own estimate of `mobile` (appended)
};

/// Removes a cell's world, so the next attach seeds a new one (tests; the supervisor does it on a fresh start).
void remove_world(const std::string& cell) noexcept;

/// A mapping of the world. Moving it keeps the mapping; destroying it unmaps (the world stays).
class World {
 public:
  /// Maps the cell's world, creating and seeding it when it does not exist yet. Reads the device
  /// parameters `cell` (required), `world.parts` (default 3), `world.seed` (default 1),
  /// `world.feeder_parts` (default 0). Returns an empty
  /// World with `error` set when the parameters are wrong or the object cannot be mapped.
  static World attach(const plugin::Params& params, std::string& error);

  /// Seeds `state` with `parts` parts laid out without overlap on the table, rotations drawn from `seed`.
  static void seed(WorldState& state, std::uint32_t parts, std::uint32_t seed);

  World() = default;
  World(World&& other) noexcept;
  World& operator=(World&& other) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  ~World();

  [[nodiscard]] bool attached() const noexcept { return shared_ != nullptr; }

  /// Runs `change` on the world under its process-shared lock (robust: a device process killed while
  /// holding it does not wedge the others).
  template <typename Change>
  auto update(Change&& change) {
    Lock lock(*this);
    return change(state());
  }
  /// A consistent copy of the world.
  [[nodiscard]] WorldState snapshot() const;

 private:
  struct Shared;
  class Lock {
   public:
    explicit Lock(const World& world);
    ~Lock();
    Lock(const Lock&) = delete;
    Lock& operator=(const Lock&) = delete;

   private:
    const World& world_;
  };
  [[nodiscard]] WorldState& state() const;

  Shared* shared_ = nullptr;
};

}  // namespace cellnet::sim
