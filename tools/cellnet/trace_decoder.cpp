// SPDX-License-Identifier: Apache-2.0
#include "trace_decoder.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>

#include "cellnet/runtime/hot_reload.hpp"
#include "cellnet/base/hash.hpp"
#include "cellnet/runtime/trace_events.hpp"

namespace cellnet::cli {

using nlohmann::json;
using runtime::TraceKind;

NetTables NetTables::from_json(const json& answer) {
  NetTables t;
  t.raw = answer;
  for (const auto& p : answer.at("places")) {
    t.places.push_back(p.at("id").get<std::string>());
    t.place_device.push_back(p.at("device").get<std::int64_t>());
    t.place_command.push_back(p.at("command").get<std::string>());
    t.initial.push_back(p.at("initial").get<std::uint32_t>());
  }
  auto arcs = [](const json& list) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (const auto& a : list) out.emplace_back(a.at(0).get<std::uint32_t>(), a.at(1).get<std::uint32_t>());
    return out;
  };
  for (const auto& tr : answer.at("transitions")) {
    t.transitions.push_back(tr.at("id").get<std::string>());
    t.inputs.push_back(arcs(tr.at("in")));
    t.outputs.push_back(arcs(tr.at("out")));
  }
  for (const auto& s : answer.at("signals")) {
    t.signals.push_back({s.at("name").get<std::string>(), s.at("kind").get<std::string>(), s.value("alarm", false)});
  }
  for (const auto& d : answer.at("devices")) t.devices.push_back(d.get<std::string>());
  t.clock_origin_ns = answer.at("clock_origin_ns").get<std::int64_t>();
  t.time_scale = answer.at("time_scale").get<double>();
  t.generation = answer.at("net").value("generation", std::uint64_t{0});
  t.update_samples(answer);
  return t;
}

void NetTables::update_samples(const json& answer) {
  if (!answer.contains("samples")) return;
  for (const auto& s : answer.at("samples")) {
    const auto id = s.at("id").get<std::size_t>();
    if (id >= samples.size()) samples.resize(id + 1);
    samples[id] = s.at("name").get<std::string>();
  }
}

double NetTables::cell_time(std::uint64_t time_ns) const {
  return (static_cast<double>(time_ns) - static_cast<double>(clock_origin_ns)) * 1e-9 * time_scale;
}

TraceDecoder::TraceDecoder(const NetTables& tables, std::vector<std::uint32_t> marking)
    : tables_(tables), marking_(std::move(marking)) {
  marking_.resize(tables_.places.size(), 0);
}

void TraceDecoder::set_marking(std::vector<std::uint32_t> marking) {
  marking_ = std::move(marking);
  marking_.resize(tables_.places.size(), 0);
  marking_known_ = true;
}

void TraceDecoder::follow_reload(const NetTables& previous) {
  const auto& initial = tables_.initial;
  std::vector<std::uint32_t> carried(tables_.places.size(), 0);
  for (std::size_t p = 0; p < carried.size(); ++p) {
    const auto old = std::find(previous.places.begin(), previous.places.end(), tables_.places[p]);
    if (old != previous.places.end()) {
      const auto at = static_cast<std::size_t>(old - previous.places.begin());
      carried[p] = at < marking_.size() ? marking_[at] : 0;
    } else if (p < initial.size()) {
      carried[p] = initial[p];
    }
  }
  marking_ = std::move(carried);
}

std::string TraceDecoder::name_of(const std::vector<std::string>& names, std::uint64_t index) const {
  return index < names.size() ? names[index] : "#" + std::to_string(index);
}

void TraceDecoder::add_status_text(const ipc::TraceEvent& e) {
  // The parts come in order, right before their STATUS event; one that does not continue the text (the tracer lost
  // events in between) starts it anew, or is dropped, so a message is never put together from two commands.
  if (e.subject == 0) {
    status_text_seq_ = e.values[0];
    status_text_.clear();
  } else if (e.values[0] != status_text_seq_ || e.subject != status_text_.size()) {
    status_text_seq_ = 0;
    status_text_.clear();
    return;
  }
  const auto* bytes = reinterpret_cast<const char*>(&e.values[1]);
  status_text_.append(bytes, std::find(bytes, bytes + runtime::STATUS_TEXT_BYTES, '\0'));
}

void TraceDecoder::add_sample_values(const ipc::TraceEvent& e) {
  // As a status's text: in order, right before their SAMPLE; a part that does not continue (events lost in
  // between) starts anew or is dropped, so a sample is never put together from two.
  if (e.values[0] == runtime::SAMPLE_EVENT_VALUES) {
    more_sample_ = e.subject;
    more_values_.clear();
  } else if (e.subject != more_sample_ || e.values[0] != runtime::SAMPLE_EVENT_VALUES + more_values_.size()) {
    more_values_.clear();
    return;
  }
  for (std::size_t i = 0; i < runtime::SAMPLE_MORE_VALUES; ++i) more_values_.push_back(std::bit_cast<double>(e.values[1 + i]));
}

json TraceDecoder::sample_values(const ipc::TraceEvent& e) {
  const std::uint64_t count = e.values[1];
  json values = json::array();
  for (std::uint64_t i = 0; i < std::min<std::uint64_t>(runtime::SAMPLE_EVENT_VALUES, count); ++i) {
    values.push_back(std::bit_cast<double>(e.values[2 + i]));
  }
  const std::uint64_t more = count > runtime::SAMPLE_EVENT_VALUES ? count - runtime::SAMPLE_EVENT_VALUES : 0;
  if (more > 0 && e.subject == more_sample_ && more_values_.size() >= more) {
    for (std::uint64_t i = 0; i < more; ++i) values.push_back(more_values_[i]);
  }
  more_values_.clear();
  return values;
}

std::vector<json> TraceDecoder::decode(const ipc::TraceEvent& e, std::uint64_t n) {
  json j = {{"n", n}, {"time_ns", e.time_ns}, {"t", tables_.cell_time(e.time_ns)}};
  std::vector<json> out;
  auto device_of_place = [&](std::uint32_t place) -> json {
    if (place >= tables_.place_device.size() || tables_.place_device[place] < 0) return nullptr;
    return name_of(tables_.devices, static_cast<std::uint64_t>(tables_.place_device[place]));
  };
  switch (static_cast<TraceKind>(e.kind)) {
    case TraceKind::FIRE: {
      j["type"] = "fire";
      j["transition"] = name_of(tables_.transitions, e.subject);
      j["seq"] = e.values[0];
      out.push_back(j);
      if (marking_known_ && e.subject < tables_.transitions.size()) {
        json changed = json::object();
        for (const auto& [p, w] : tables_.inputs[e.subject]) marking_[p] -= std::min(marking_[p], w);
        for (const auto& [p, w] : tables_.outputs[e.subject]) marking_[p] += w;
        for (const auto& [p, w] : tables_.inputs[e.subject]) changed[tables_.places[p]] = marking_[p];
        for (const auto& [p, w] : tables_.outputs[e.subject]) changed[tables_.places[p]] = marking_[p];
        json marked = json::object();
        for (std::size_t p = 0; p < marking_.size(); ++p) {
          if (marking_[p] > 0) marked[tables_.places[p]] = marking_[p];
        }
        out.push_back({{"n", n}, {"time_ns", e.time_ns}, {"t", j["t"]}, {"type", "marking"}, {"after", e.values[0]},
                       {"changed", changed}, {"marked", marked}});
      }
      return out;
    }
    case TraceKind::COMMAND:
      j["type"] = "command";
      j["place"] = name_of(tables_.places, e.subject);
      j["seq"] = e.values[0];
      j["device"] = name_of(tables_.devices, e.values[1]);
      j["command"] = e.subject < tables_.place_command.size() ? tables_.place_command[e.subject] : "";
      break;
    case TraceKind::STATUS:
      j["type"] = "status";
      j["place"] = name_of(tables_.places, e.subject);
      j["device"] = device_of_place(e.subject);
      j["seq"] = e.values[0];
      j["status"] = e.values[1] == 1 ? "done" : "failed";
      j["message"] = status_text_seq_ == e.values[0] ? status_text_ : "";
      status_text_seq_ = 0;
      status_text_.clear();
      break;
    case TraceKind::STATUS_TEXT:
      add_status_text(e);
      return out;  // shown with its status
    case TraceKind::SIGNAL:
      j["type"] = "signal";
      j["signal"] = e.subject < tables_.signals.size() ? tables_.signals[e.subject].name : "#" + std::to_string(e.subject);
      j["value"] = e.values[0] != 0;
      break;
    case TraceKind::ALARM:
      j["type"] = "alarm";
      j["alarm"] = e.subject < tables_.signals.size() ? tables_.signals[e.subject].name : "#" + std::to_string(e.subject);
      j["place"] = name_of(tables_.places, e.values[0]);
      j["device"] = device_of_place(static_cast<std::uint32_t>(e.values[0]));
      break;
    case TraceKind::DEVICE: {
      static constexpr const char* states[] = {"?", "attached", "lost", "detached"};
      j["type"] = "device";
      j["device"] = name_of(tables_.devices, e.subject);
      j["state"] = e.values[0] <= 3 ? states[e.values[0]] : "?";
      break;
    }
    case TraceKind::SAMPLE: {
      j["type"] = "sample";
      j["device"] = name_of(tables_.devices, e.values[0]);
      j["sample"] = name_of(tables_.samples, e.subject);
      j["values"] = sample_values(e);
      j["count"] = e.values[1];  // more than `values` when the events of its further values were lost
      break;
    }
    case TraceKind::SAMPLE_VALUES:
      add_sample_values(e);
      return out;  // shown with its sample
    case TraceKind::FORCE:
      j["type"] = "force";
      j["signal"] = e.subject < tables_.signals.size() ? tables_.signals[e.subject].name : "#" + std::to_string(e.subject);
      j["forced"] = e.values[0] != 0;
      j["value"] = e.values[1] != 0;
      break;
    case TraceKind::RELOAD:
      j["type"] = "reload";
      j["generation"] = e.subject;
      j["old_hash"] = base::to_hex(e.values[0]);
      j["new_hash"] = base::to_hex(e.values[1]);
      j["places"] = e.values[2];
      j["transitions"] = e.values[3];
      break;
    case TraceKind::CHOICE:
      j["type"] = "choice";
      j["transition"] = name_of(tables_.transitions, e.subject);
      j["conflict"] = name_of(tables_.places, e.values[0]);
      break;
    case TraceKind::HOLD:
      j["type"] = "break";
      j["transition"] = name_of(tables_.transitions, e.subject);
      j["state"] = e.values[0] != 0 ? "held" : "continued";
      break;
    default:
      // A kind this build does not name (added by a newer supervisor): shown raw rather than dropped.
      j["type"] = "event";
      j["kind"] = e.kind;
      j["subject"] = e.subject;
      j["values"] = {e.values[0], e.values[1], e.values[2], e.values[3], e.values[4]};
      break;
  }
  out.push_back(std::move(j));
  return out;
}

std::string event_line(const json& e) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%10.3f  ", e.value("t", 0.0));
  const std::string type = e.value("type", "");
  std::string text;
  auto str = [&](const char* key) { return e.contains(key) && e[key].is_string() ? e[key].get<std::string>() : std::string("-"); };
  if (type == "fire") {
    text = "fire     " + str("transition") + " (#" + std::to_string(e.value("seq", 0ULL)) + ")";
  } else if (type == "marking") {
    text = "marking ";
    for (const auto& [place, tokens] : e["marked"].items()) {
      text += " " + place + (tokens.get<std::uint32_t>() > 1 ? "*" + tokens.dump() : "");
    }
    if (e["marked"].empty()) text += " (empty)";
  } else if (type == "command") {
    text = "command  " + str("place") + " -> " + str("device") + " " + str("command") + " (cmd " +
           std::to_string(e.value("seq", 0ULL)) + ")";
  } else if (type == "status") {
    text = "status   " + str("place") + ": " + str("status") + " (cmd " + std::to_string(e.value("seq", 0ULL)) + ")";
    if (!e.value("message", "").empty()) text += ": " + str("message");
  } else if (type == "signal") {
    text = "signal   " + str("signal") + " = " + (e.value("value", false) ? "1" : "0");
  } else if (type == "alarm") {
    text = "ALARM    " + str("alarm") + " (place " + str("place") + ")";
  } else if (type == "device") {
    text = "device   " + str("device") + " " + str("state");
  } else if (type == "sample") {
    text = "sample   " + str("device") + "." + str("sample") + " =";
    for (const auto& v : e["values"]) {
      char number[32];
      std::snprintf(number, sizeof number, " %g", v.get<double>());
      text += number;
    }
  } else if (type == "force") {
    text = "force    " + str("signal") + (e.value("forced", false) ? " forced to " : " released, now ") +
           (e.value("value", false) ? "1" : "0");
  } else if (type == "reload") {
    text = "RELOAD   generation " + std::to_string(e.value("generation", 0ULL)) + ": net " + str("old_hash") + " -> " +
           str("new_hash") + " (" + std::to_string(e.value("places", 0ULL)) + " places, " +
           std::to_string(e.value("transitions", 0ULL)) + " transitions)";
  } else if (type == "choice") {
    text = "CHOICE   " + str("transition") + " (conflict at " + str("conflict") + ")";
  } else if (type == "break") {
    text = std::string("BREAK    ") + (str("state") == "held" ? "held before " : "continued at ") + str("transition");
  } else {
    text = "event    " + e.dump();
  }
  return stamp + text;
}

bool TraceFilter::keeps(const json& e, const NetTables& tables) const {
  const std::string type = e.value("type", "");
  if (!device.empty()) {
    if (!e.contains("device") || !e["device"].is_string() || e["device"].get<std::string>() != device) return false;
  }
  if (place.empty()) return true;
  if (type == "fire") {
    const std::string name = e.value("transition", "");
    for (std::size_t t = 0; t < tables.transitions.size(); ++t) {
      if (tables.transitions[t] != name) continue;
      for (const auto* arcs : {&tables.inputs[t], &tables.outputs[t]}) {
        for (const auto& [p, w] : *arcs) {
          if (tables.places[p] == place) return true;
        }
      }
    }
    return false;
  }
  if (type == "marking") return e["changed"].contains(place);
  return e.contains("place") && e["place"].is_string() && e["place"].get<std::string>() == place;
}

}  // namespace cellnet::cli
