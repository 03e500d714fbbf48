// SPDX-License-Identifier: Apache-2.0
#include "cellnet/net/gate.hpp"

#include <array>
#include <utility>

namespace cellnet::net {
namespace {

bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_ident_char(char c) { return is_ident_start(c) || (c >= '0' && c <= '9'); }
bool is_joiner(char c) { return c == '.' || c == '/' || c == '-'; }

constexpr std::array<std::pair<GateKind, const char*>, 4> PREFIXED{{
    {GateKind::PLACE, "place:"},
    {GateKind::DONE, "done:"},
    {GateKind::FAILED, "failed:"},
    {GateKind::TIMEOUT, "timeout:"},
}};

}  // namespace

bool is_signal_name(std::string_view text) {
  bool at_start = true;
  for (char c : text) {
    if (at_start) {
      if (!is_ident_start(c)) return false;
      at_start = false;
    } else if (is_joiner(c)) {
      at_start = true;
    } else if (!is_ident_char(c)) {
      return false;
    }
  }
  return !at_start;
}

std::optional<ParsedGate> parse_gate(std::string_view text) {
  for (const auto& [kind, prefix] : PREFIXED) {
    std::string_view p{prefix};
    if (text.substr(0, p.size()) == p) {
      std::string_view rest = text.substr(p.size());
      if (!is_signal_name(rest)) return std::nullopt;
      return ParsedGate{kind, std::string{rest}};
    }
  }
  if (!is_signal_name(text)) return std::nullopt;
  return ParsedGate{GateKind::SIGNAL, std::string{text}};
}

const char* gate_prefix(GateKind kind) {
  for (const auto& [k, prefix] : PREFIXED) {
    if (k == kind) return prefix;
  }
  return "";
}

}  // namespace cellnet::net
