// SPDX-License-Identifier: Apache-2.0
// The journal's record line and the state differences it carries.
#include "journal/journal_record.hpp"

#include <array>
#include <cstdio>

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

constexpr auto CRC_TABLE = make_crc_table();

json timeouts_json(const net::CompiledNet& net, const engine::EngineState& s) {
  json out = json::array();
  for (const auto& t : s.timeouts) out.push_back(json::array({t.at, net.place_ids[t.place], t.command_seq}));
  return out;
}

bool same_timeouts(const engine::EngineState& a, const engine::EngineState& b) {
  if (a.timeouts.size() != b.timeouts.size()) return false;
  for (std::size_t i = 0; i < a.timeouts.size(); ++i) {
    if (a.timeouts[i].at != b.timeouts[i].at || a.timeouts[i].place != b.timeouts[i].place ||
        a.timeouts[i].command_seq != b.timeouts[i].command_seq) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) noexcept {
  std::uint32_t c = 0xFFFFFFFFU;
  for (const char ch : bytes) c = CRC_TABLE[(c ^ static_cast<unsigned char>(ch)) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

std::string record_line(const json& record) {
  const std::string text = record.dump();
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x ", crc32(text));
  return crc + text + "\n";
}

engine::EngineState empty_state(const net::CompiledNet& net) {
  engine::EngineState s;
  s.tokens.assign(net.place_count(), 0);
  s.signals.assign(net.signals.size(), 0);
  s.running_command.assign(net.place_count(), 0);
  s.round_robin.assign(net.place_count(), UINT32_MAX);
  return s;
}

StateCodec::StateCodec(const net::CompiledNet& net) : net_(net) {
  for (net::PlaceId p = 0; p < net.place_count(); ++p) places_.emplace(net.place_ids[p], p);
  for (net::SignalId s = 0; s < net.signals.size(); ++s) signals_.emplace(net.signals[s].name, s);
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) transitions_.emplace(net.transition_ids[t], t);
}

std::int64_t StateCodec::place(const std::string& id) const {
  const auto it = places_.find(id);
  return it == places_.end() ? -1 : static_cast<std::int64_t>(it->second);
}

void StateCodec::write_difference(const engine::EngineState& before, const engine::EngineState& after, json& record) const {
  json tokens = json::object();
  json running = json::object();
  json round_robin = json::object();
  for (net::PlaceId p = 0; p < net_.place_count(); ++p) {
    if (before.tokens[p] != after.tokens[p]) tokens[net_.place_ids[p]] = after.tokens[p];
    if (before.running_command[p] != after.running_command[p]) running[net_.place_ids[p]] = after.running_command[p];
    if (before.round_robin[p] != after.round_robin[p]) {
      round_robin[net_.place_ids[p]] =
          after.round_robin[p] == UINT32_MAX ? json(nullptr) : json(net_.transition_ids[after.round_robin[p]]);
    }
  }
  json signals = json::object();
  for (net::SignalId s = 0; s < net_.signals.size(); ++s) {
    if (before.signals[s] != after.signals[s]) signals[net_.signals[s].name] = after.signals[s];
  }
  if (!tokens.empty()) record["tokens"] = std::move(tokens);
  if (!signals.empty()) record["signals"] = std::move(signals);
  if (!running.empty()) record["running"] = std::move(running);
  if (!round_robin.empty()) record["round_robin"] = std::move(round_robin);
  if (!same_timeouts(before, after)) record["timeouts"] = timeouts_json(net_, after);
  if (before.firing_seq != after.firing_seq) record["firings"] = after.firing_seq;
  if (before.command_seq != after.command_seq) record["commands"] = after.command_seq;
  if (before.now != after.now) record["now"] = after.now;
}

std::string StateCodec::apply_difference(const json& record, engine::EngineState& state) const {
  auto each = [&](const char* key, auto&& apply) -> std::string {
    if (!record.contains(key)) return {};
    const json& map = record[key];
    if (!map.is_object()) return std::string("`") + key + "` is not an object";
    for (const auto& [name, value] : map.items()) {
      if (auto why = apply(name, value); !why.empty()) return why;
    }
    return {};
  };
  auto place_of = [&](const std::string& name, net::PlaceId& p) {
    const auto it = places_.find(name);
    if (it == places_.end()) return false;
    p = it->second;
    return true;
  };
  std::string why = each("tokens", [&](const std::string& name, const json& v) -> std::string {
    net::PlaceId p = 0;
    if (!place_of(name, p)) return "names place '" + name + "', which the net does not have";
    if (!v.is_number_unsigned()) return "gives place '" + name + "' a token count that is not a number";
    state.tokens[p] = v.get<std::uint32_t>();
    return {};
  });
  if (why.empty()) {
    why = each("running", [&](const std::string& name, const json& v) -> std::string {
      net::PlaceId p = 0;
      if (!place_of(name, p) || net_.place_action[p] < 0) return "names action place '" + name + "', which the net does not have";
      if (!v.is_number_unsigned()) return "gives place '" + name + "' a command that is not a number";
      state.running_command[p] = v.get<std::uint64_t>();
      return {};
    });
  }
  if (why.empty()) {
    why = each("signals", [&](const std::string& name, const json& v) -> std::string {
      const auto it = signals_.find(name);
      if (it == signals_.end()) return "names signal '" + name + "', which the net does not have";
      if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 1) return "gives signal '" + name + "' a value other than 0 or 1";
      state.signals[it->second] = static_cast<std::uint8_t>(v.get<std::uint64_t>());
      return {};
    });
  }
  if (why.empty()) {
    why = each("round_robin", [&](const std::string& name, const json& v) -> std::string {
      net::PlaceId p = 0;
      if (!place_of(name, p)) return "names place '" + name + "', which the net does not have";
      if (v.is_null()) {
        state.round_robin[p] = UINT32_MAX;
        return {};
      }
      const auto it = v.is_string() ? transitions_.find(v.get<std::string>()) : transitions_.end();
      if (it == transitions_.end()) return "names a transition the net does not have";
      state.round_robin[p] = it->second;
      return {};
    });
  }
  if (!why.empty()) return why;
  if (record.contains("timeouts")) {
    const json& list = record["timeouts"];
    if (!list.is_array()) return "`timeouts` is not a list";
    state.timeouts.clear();
    for (const auto& t : list) {
      net::PlaceId p = 0;
      if (!t.is_array() || t.size() != 3 || !t[0].is_number() || !t[1].is_string() || !t[2].is_number_unsigned() ||
          !place_of(t[1].get<std::string>(), p)) {
        return "has a timeout that is not [time, place, command] of this net";
      }
      state.timeouts.push_back({t[0].get<double>(), p, t[2].get<std::uint64_t>()});
    }
  }
  auto number = [&](const char* key, auto& out) -> bool {
    if (!record.contains(key)) return true;
    if (!record[key].is_number()) return false;
    out = record[key].get<std::remove_reference_t<decltype(out)>>();
    return true;
  };
  if (!number("firings", state.firing_seq) || !number("commands", state.command_seq) || !number("now", state.now)) {
    return "has a counter that is not a number";
  }
  return {};
}

}  // namespace cellnet::runtime::detail
