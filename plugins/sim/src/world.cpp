// SPDX-License-Identifier: Apache-2.0
// The shared simulated world: one POSIX shared memory object per cell, guarded by a robust process-shared
// mutex. Boost.Interprocess has no robust mutex, and a device process killed with SIGKILL (a reliability
// test does that) must not leave the world locked, so this uses pthreads directly.
#include "cellnet/sim/world.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <utility>

#include "cellnet/plugin/run_objects.hpp"

namespace cellnet::sim {

namespace {
constexpr std::uint64_t WORLD_MAGIC = 0x63656c6c776f726cULL;  // "cellworl"
constexpr std::uint32_t WORLD_VERSION = 2;  // 2: the hand

/// The world's shared memory object: one of the cell's run objects, so a fresh start of the cell removes it.
std::string world_object_name(const std::string& cell) { return plugin::run_object_name(cell, "world"); }
}  // namespace

struct World::Shared {
  std::uint64_t magic = 0;
  std::uint32_t version = 0;
  std::atomic<std::uint32_t> ready{0};
  pthread_mutex_t mutex;
  WorldState state;
};

void remove_world(const std::string& cell) noexcept { shm_unlink(("/" + world_object_name(cell)).c_str()); }

void World::seed(WorldState& state, std::uint32_t parts, std::uint32_t seed) {
  state = WorldState{};
  state.part_count = std::min<std::uint32_t>(parts, max_parts);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> angle(0.0, 180.0);
  std::uniform_real_distribution<double> jitter(-8.0, 8.0);
  // A grid of cells, one part per cell, so parts never overlap whatever their rotation.
  const auto columns = static_cast<std::uint32_t>(std::ceil(std::sqrt(static_cast<double>(state.part_count))));
  const std::uint32_t rows = columns == 0 ? 0 : (state.part_count + columns - 1) / columns;
  for (std::uint32_t i = 0; i < state.part_count; ++i) {
    Part& p = state.parts[i];
    p.id = i + 1;
    p.state = PartState::AT_STATION;
    const double cell_w = table_width_mm / columns;
    const double cell_d = table_depth_mm / std::max<std::uint32_t>(rows, 1);
    p.length_mm = std::min(60.0, 0.6 * std::min(cell_w, cell_d));
    p.width_mm = 0.5 * p.length_mm;
    p.x_mm = (i % columns + 0.5) * cell_w + jitter(random) * cell_w / 200.0;
    p.y_mm = (i / columns + 0.5) * cell_d + jitter(random) * cell_d / 200.0;
    p.angle_deg = angle(random);
  }
}

World World::attach(const plugin::Params& params, std::string& error) {
  World world;
  const auto cell = params.find("cell");
  if (cell == params.end() || cell->second.empty()) {
    error = "the simulated world needs the `cell` parameter (the supervisor passes it)";
    return world;
  }
  std::uint32_t parts = 3;
  std::uint32_t seed_value = 1;
  std::uint32_t feeder_parts = 0;
  using plugin::ParamType;
  // The world's own keys come from the cell's `world:` section, which no device declares: read here.
  const std::tuple<plugin::ParamSpec, std::uint32_t*> counts[] = {
      {{.name = "world.parts", .type = ParamType::INTEGER, .min = 0, .max = double{max_parts}}, &parts},
      {{.name = "world.seed", .type = ParamType::INTEGER, .min = 0, .max = 4294967295.0}, &seed_value},
      {{.name = "world.feeder_parts", .type = ParamType::INTEGER, .min = 0, .max = 4294967295.0}, &feeder_parts}};
  for (const auto& [spec, target] : counts) {
    const auto it = params.find(spec.name);
    if (it == params.end()) continue;
    const auto value = plugin::parse_value(spec, it->first, it->second, error);
    if (!value) return world;
    *target = static_cast<std::uint32_t>(value->integer);
  }
  const std::string name = "/" + world_object_name(cell->second);
  bool creator = true;
  int fd = shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  if (fd < 0 && errno == EEXIST) {
    creator = false;
    fd = shm_open(name.c_str(), O_RDWR, 0600);
  }
  if (fd < 0) {
    error = "simulated world " + name + ": shm_open: " + std::strerror(errno);
    return world;
  }
  if (creator && ftruncate(fd, sizeof(Shared)) != 0) {
    error = "simulated world " + name + ": ftruncate: " + std::strerror(errno);
    close(fd);
    shm_unlink(name.c_str());
    return world;
  }
  // Another device may have created the object a moment ago and not sized it yet.
  for (int i = 0; !creator && i < 1000; ++i) {
    struct stat st {};
    if (fstat(fd, &st) == 0 && static_cast<std::size_t>(st.st_size) >= sizeof(Shared)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  void* mapped = mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (mapped == MAP_FAILED) {
    error = "simulated world " + name + ": mmap: " + std::strerror(errno);
    return world;
  }
  auto* shared = static_cast<Shared*>(mapped);
  if (creator) {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_setpshared(&attr, PTHREAD_PROCESS_SHARED);
    pthread_mutexattr_setrobust(&attr, PTHREAD_MUTEX_ROBUST);
    pthread_mutex_init(&shared->mutex, &attr);
    pthread_mutexattr_destroy(&attr);
    seed(shared->state, parts, seed_value);
    shared->state.feeder_parts = feeder_parts;
    shared->magic = WORLD_MAGIC;
    shared->version = WORLD_VERSION;
    shared->ready.store(1, std::memory_order_release);
  } else {
    for (int i = 0; i < 1000 && shared->ready.load(std::memory_order_acquire) == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (shared->ready.load(std::memory_order_acquire) == 0 || shared->magic != WORLD_MAGIC ||
        shared->version != WORLD_VERSION) {
      munmap(mapped, sizeof(Shared));
      error = "simulated world " + name + " is not a world of this cellnet version; remove it or start the cell afresh";
      return world;
    }
  }
  world.shared_ = shared;
  return world;
}

World::World(World&& other) noexcept : shared_(std::exchange(other.shared_, nullptr)) {}

World& World::operator=(World&& other) noexcept {
  if (this != &other) {
    if (shared_ != nullptr) munmap(shared_, sizeof(Shared));
    shared_ = std::exchange(other.shared_, nullptr);
  }
  return *this;
}

World::~World() {
  if (shared_ != nullptr) munmap(shared_, sizeof(Shared));
}

World::Lock::Lock(const World& world) : world_(world) {
  // EOWNERDEAD: the holder died mid-update; the world's fields are plain values, so it stays usable.
  if (pthread_mutex_lock(&world_.shared_->mutex) == EOWNERDEAD) pthread_mutex_consistent(&world_.shared_->mutex);
}

World::Lock::~Lock() { pthread_mutex_unlock(&world_.shared_->mutex); }

WorldState& World::state() const { return shared_->state; }

WorldState World::snapshot() const {
  Lock lock(*this);
  return shared_->state;
}

}  // namespace cellnet::sim
