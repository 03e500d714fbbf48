// SPDX-License-Identifier: Apache-2.0
// Gate rings of a split cell in one POSIX shared memory board (paper Fig. 10, 11: internal gate signals).
#include "cellnet/ipc/gate_transport.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <cstring>
#include <new>
#include <optional>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/ipc/spsc_ring.hpp"

namespace cellnet::ipc {
namespace {

constexpr std::uint64_t board_magic = 0x63656c6c67617465ULL;  // "cellgate"
constexpr std::uint16_t gate_message_type = 1;
constexpr std::uint16_t gate_message_version = 1;
/// Slots per ring: each update takes one, and a handshake has a few in flight at a time.
constexpr std::size_t gate_ring_slots = 256;

Error system_error(const std::string& what) { return Error{ErrorCode::SYSTEM, what + ": " + std::strerror(errno)}; }

}  // namespace

struct ShmGateTransport::Board {
  std::uint64_t magic = board_magic;
  std::uint64_t controllers = 0;
  SpscRing<gate_ring_slots> rings[max_controllers][max_controllers];  ///< [from][to]
};

/// A receiver's cell segment, mapped once it exists, to ring its engine doorbell.
struct ShmGateTransport::Peer {
  std::optional<CellSegment> segment;
};

std::string gate_board_name(std::string_view cell) { return "cellnet-gates." + std::string(cell); }

Result<bool> ShmGateTransport::create_board(std::string_view cell, std::size_t controllers) {
  if (controllers == 0 || controllers > max_controllers) {
    return Error{ErrorCode::INVALID_ARGUMENT, "a split cell has 1 to " + std::to_string(max_controllers) +
                                                  " controllers, not " + std::to_string(controllers)};
  }
  const std::string name = "/" + gate_board_name(cell);
  ::shm_unlink(name.c_str());
  const int fd = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  if (fd < 0) return system_error("gate board " + name + ": shm_open");
  if (::ftruncate(fd, sizeof(Board)) != 0) {
    const Error e = system_error("gate board " + name + ": ftruncate");
    ::close(fd);
    return e;
  }
  void* map = ::mmap(nullptr, sizeof(Board), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return system_error("gate board " + name + ": mmap");
  auto* board = new (map) Board();
  board->controllers = controllers;
  ::munmap(map, sizeof(Board));
  return true;
}

bool ShmGateTransport::remove_board(std::string_view cell) noexcept {
  return ::shm_unlink(("/" + gate_board_name(cell)).c_str()) == 0;
}

Result<std::unique_ptr<ShmGateTransport>> ShmGateTransport::open(std::string_view cell,
                                                                 std::vector<std::string> controllers,
                                                                 std::size_t me) {
  assert(me < controllers.size());
  const std::string name = "/" + gate_board_name(cell);
  const int fd = ::shm_open(name.c_str(), O_RDWR, 0600);
  if (fd < 0) return system_error("gate board " + name + " (made by `cellnet run --split-by controller`): shm_open");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<std::size_t>(st.st_size) != sizeof(Board)) {
    ::close(fd);
    return Error{ErrorCode::MISMATCH, "gate board " + name + " has another size: made by another build"};
  }
  void* map = ::mmap(nullptr, sizeof(Board), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return system_error("gate board " + name + ": mmap");
  auto* board = static_cast<Board*>(map);
  if (board->magic != board_magic || board->controllers != controllers.size()) {
    ::munmap(map, sizeof(Board));
    return Error{ErrorCode::MISMATCH, "gate board " + name + " was made for another split of the cell"};
  }
  return std::unique_ptr<ShmGateTransport>(new ShmGateTransport(std::string(cell), std::move(controllers), me, board));
}

ShmGateTransport::ShmGateTransport(std::string cell, std::vector<std::string> controllers, std::size_t me, Board* board)
    : cell_(std::move(cell)), controllers_(std::move(controllers)), me_(me), board_(board) {
  for (std::size_t i = 0; i < controllers_.size(); ++i) peers_.push_back(std::make_unique<Peer>());
}

ShmGateTransport::~ShmGateTransport() { ::munmap(board_, sizeof(Board)); }

bool ShmGateTransport::push(std::size_t to, const GateUpdate& update) {
  const auto status = board_->rings[me_][to].try_push(gate_message_type, gate_message_version,
                                                      std::as_bytes(std::span(&update, 1)));
  if (status != PushStatus::OK) return false;
  ++sent_;
  wake(to);
  return true;
}

void ShmGateTransport::wake(std::size_t to) {
  Peer& peer = *peers_[to];
  if (!peer.segment) {
    // Not up yet: it drains its rings when it starts.
    auto attached = CellSegment::attach(segment_name(cell_, controllers_[to]));
    if (!attached) return;
    peer.segment.emplace(std::move(attached.value()));
  }
  peer.segment->layout().engine_doorbell.ring();
}

void ShmGateTransport::send(std::size_t to, const GateUpdate& update) {
  assert(to < controllers_.size() && to != me_);
  // Behind a waiting update to the same controller, this one waits too: a gate's values arrive in order.
  if (!waiting_.empty() || !push(to, update)) waiting_.emplace_back(to, update);
}

bool ShmGateTransport::flush() {
  while (!waiting_.empty() && push(waiting_.front().first, waiting_.front().second)) waiting_.pop_front();
  // A peer that was not up at the first push gets its doorbell rung again until it is.
  for (std::size_t to = 0; to < controllers_.size(); ++to) {
    if (to != me_ && !peers_[to]->segment && board_->rings[me_][to].has_message()) wake(to);
  }
  return waiting_.empty();
}

bool ShmGateTransport::receive(GateUpdate& update) {
  ReceivedFrame frame;
  for (std::size_t from = 0; from < controllers_.size(); ++from) {
    if (from == me_) continue;
    if (board_->rings[from][me_].try_pop(frame) != PopStatus::OK) continue;
    assert(frame.header.size == sizeof update);
    std::memcpy(&update, frame.payload, sizeof update);
    ++received_;
    return true;
  }
  return false;
}

bool ShmGateTransport::pending() const {
  for (std::size_t from = 0; from < controllers_.size(); ++from) {
    if (from != me_ && board_->rings[from][me_].has_message()) return true;
  }
  return false;
}

}  // namespace cellnet::ipc
