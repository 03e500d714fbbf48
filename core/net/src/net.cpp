// SPDX-License-Identifier: Apache-2.0
#include "cellnet/net/net.hpp"

#include <algorithm>

namespace cellnet::net {

const Place* Net::find_place(const std::string& id) const {
  auto it = std::find_if(places.begin(), places.end(), [&](const Place& p) { return p.id == id; });
  return it == places.end() ? nullptr : &*it;
}

const Transition* Net::find_transition(const std::string& id) const {
  auto it = std::find_if(transitions.begin(), transitions.end(), [&](const Transition& t) { return t.id == id; });
  return it == transitions.end() ? nullptr : &*it;
}

const char* to_string(Semantics semantics) { return semantics == Semantics::CE ? "ce" : "pt"; }

const char* to_string(Policy policy) {
  switch (policy) {
    case Policy::FIRST: return "first";
    case Policy::ROUND_ROBIN: return "round-robin";
    case Policy::RANDOM: return "random";
    case Policy::EXTERNAL: return "external";
  }
  return "first";
}

const char* to_string(PropertyKind kind) {
  switch (kind) {
    case PropertyKind::NEVER: return "never";
    case PropertyKind::ALWAYS: return "always";
    case PropertyKind::REACHABLE: return "reachable";
  }
  return "never";
}

std::optional<Semantics> parse_semantics(const std::string& text) {
  if (text == "ce") return Semantics::CE;
  if (text == "pt") return Semantics::PT;
  return std::nullopt;
}

std::optional<Policy> parse_policy(const std::string& text) {
  for (Policy p : {Policy::FIRST, Policy::ROUND_ROBIN, Policy::RANDOM, Policy::EXTERNAL}) {
    if (text == to_string(p)) return p;
  }
  return std::nullopt;
}

}  // namespace cellnet::net
