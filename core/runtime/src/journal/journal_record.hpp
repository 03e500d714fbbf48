// SPDX-License-Identifier: Apache-2.0
#pragma once
// The journal's record line (CRC-32, JSON) and the state differences a record carries.

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/engine/engine.hpp"

namespace cellnet::runtime::detail {

/// The journal format this build writes and reads.
inline constexpr int JOURNAL_FORMAT = 1;

/// CRC-32 (IEEE 802.3, the zlib one) of `bytes`.
std::uint32_t crc32(std::string_view bytes) noexcept;

/// One record line: "CRC JSON\n".
std::string record_line(const nlohmann::json& record);

/// An engine state of `net` with nothing marked, raised or running: the base of the `start` record.
engine::EngineState empty_state(const net::CompiledNet& net);

/// Writes and reads the state differences of records, by name (not index), so that a journal reads well and
/// one written for another net is noticed.
class StateCodec {
 public:
  explicit StateCodec(const net::CompiledNet& net);
  /// Writes into `record` what differs from `before` to `after`.
  void write_difference(const engine::EngineState& before, const engine::EngineState& after, nlohmann::json& record) const;
  /// Applies the differences of `record` to `state`; "" or what in the record does not fit the net.
  std::string apply_difference(const nlohmann::json& record, engine::EngineState& state) const;
  /// The place named `id`, or -1.
  [[nodiscard]] std::int64_t place(const std::string& id) const;

 private:
  const net::CompiledNet& net_;
  std::unordered_map<std::string, net::PlaceId> places_;
  std::unordered_map<std::string, net::SignalId> signals_;
  std::unordered_map<std::string, net::TransitionId> transitions_;
};

}  // namespace cellnet::runtime::detail
