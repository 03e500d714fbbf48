// SPDX-License-Identifier: Apache-2.0
// A shared variable's value handed over with its mutex between the controllers of a split cell.
#include "split/variable_handover.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace cellnet::runtime::detail {
namespace {

constexpr std::uint32_t word_bytes = sizeof(std::uint32_t);

/// A value's link: the value bit, its sender (8 bits), its table cell (8 bits), the word (8 bits; 0 the
/// hand-over number, then the value's words from 1).
std::uint32_t link_of(std::size_t from, int cell, std::uint32_t word) {
  return VariableHandover::value_link | static_cast<std::uint32_t>(from) << 16U |
         static_cast<std::uint32_t>(cell) << 8U | word;
}

static_assert(ipc::max_controllers <= 0xFF && ipc::shared_variable_cells <= 0xFF &&
                  ipc::max_variable_size / word_bytes < 0xFF,
              "a value's link holds its sender, cell and word in 8 bits each");

}  // namespace

VariableHandover::VariableHandover(std::size_t me, std::size_t controllers, ipc::CellVariables& table,
                                   std::vector<Guarded> guarded)
    : me_(me), controllers_(controllers), table_(table), guarded_(std::move(guarded)) {}

void VariableHandover::rebind(std::size_t me, std::size_t controllers, std::vector<Guarded> guarded) {
  me_ = me;
  controllers_ = controllers;
  guarded_ = std::move(guarded);
  // At rest nothing is half received; what might be is of a variable the new net dropped, or went to the old owner.
  arriving_.clear();
}

std::vector<VariableHandover::Guarded> guarded_variables(const net::Net& whole, const SplitPlan& plan,
                                                         const ipc::CellVariables& table) {
  std::vector<VariableHandover::Guarded> guarded;
  for (const auto& v : whole.variables) {
    if (v.mutex.empty()) continue;
    const auto place = std::find_if(whole.places.begin(), whole.places.end(),
                                    [&](const net::Place& p) { return p.id == v.mutex; });
    const int owner = place == whole.places.end() ? -1 : plan.find(place->controller);
    const int cell = table.find(v.name);
    if (owner >= 0 && cell >= 0) guarded.push_back({cell, static_cast<std::size_t>(owner)});
  }
  return guarded;
}

const VariableHandover::Guarded* VariableHandover::guarded(int cell) const {
  const auto it = std::find_if(guarded_.begin(), guarded_.end(), [&](const Guarded& g) { return g.cell == cell; });
  return it == guarded_.end() ? nullptr : &*it;
}

std::vector<VariableHandover::Message> VariableHandover::messages(std::size_t from, int cell,
                                                                  std::uint64_t handovers,
                                                                  std::span<const std::byte> value, std::size_t to) {
  std::vector<Message> out;
  // A hand-over number above 2^32 would take a process releasing a mutex every microsecond for over an hour.
  out.push_back({to, {link_of(from, cell, 0), static_cast<std::uint32_t>(handovers)}});
  for (std::uint32_t w = 0; w * word_bytes < value.size(); ++w) {
    std::uint32_t word = 0;
    std::memcpy(&word, value.data() + w * word_bytes, std::min<std::size_t>(word_bytes, value.size() - w * word_bytes));
    out.push_back({to, {link_of(from, cell, w + 1), word}});
  }
  return out;
}

std::vector<VariableHandover::Message> VariableHandover::release(int cell) {
  const Guarded* g = guarded(cell);
  if (g == nullptr || controllers_ < 2) return {};
  const std::uint64_t handovers = table_.count_handover(cell);
  std::vector<std::byte> value(table_.size(cell));
  table_.read(cell, value);
  if (g->owner != me_) return messages(me_, cell, handovers, value, g->owner);
  std::vector<Message> out;
  for (std::size_t to = 0; to < controllers_; ++to) {
    if (to == me_) continue;
    auto some = messages(me_, cell, handovers, value, to);
    out.insert(out.end(), some.begin(), some.end());
  }
  return out;
}

bool VariableHandover::take(const ipc::GateUpdate& update, std::vector<Message>& forward) {
  if ((update.link & value_link) == 0) return false;
  const std::size_t from = (update.link >> 16U) & 0xFFU;
  const int cell = static_cast<int>((update.link >> 8U) & 0xFFU);
  const std::uint32_t word = update.link & 0xFFU;
  const Guarded* g = guarded(cell);
  if (g == nullptr) return true;  // a net this controller does not run (a reload on the way): nothing to store
  auto& words = arriving_[{from, cell}];
  if (word == 0) words.clear();
  if (word != words.size()) return true;  // a word out of its place cannot come on an ordered transport
  words.push_back(update.value);
  const std::size_t size = table_.size(cell);
  if ((words.size() - 1) * word_bytes < size) return true;
  std::vector<std::byte> value(size);
  std::memcpy(value.data(), words.data() + 1, size);
  const std::uint64_t handovers = words[0];
  words.clear();
  (void)table_.store(cell, handovers, value);  // refused: this table has it, or a newer one
  if (g->owner != me_) return true;
  for (std::size_t to = 0; to < controllers_; ++to) {
    if (to == me_ || to == from) continue;
    auto some = messages(me_, cell, handovers, value, to);  // what came, not what this table holds
    forward.insert(forward.end(), some.begin(), some.end());
  }
  return true;
}

}  // namespace cellnet::runtime::detail
