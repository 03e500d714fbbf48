// SPDX-License-Identifier: Apache-2.0
// A cell's performance figures, one definition for a live cell, a resumed journal and a record.
#include "cellnet/runtime/cell_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <variant>

namespace cellnet::runtime {

using nlohmann::json;

namespace {

json figures_json(const DurationFigures& f) {
  if (f.count == 0) return {{"count", 0}, {"mean_s", nullptr}, {"min_s", nullptr}, {"max_s", nullptr}, {"p95_s", nullptr}};
  return {{"count", f.count}, {"mean_s", f.mean_s}, {"min_s", f.min_s}, {"max_s", f.max_s}, {"p95_s", f.p95_s}};
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s);
  return text;
}

/// `text` left-aligned in `width` columns (at least one space after it).
std::string column(const std::string& text, std::size_t width) {
  return text.size() + 1 >= width ? text + " " : text + std::string(width - text.size(), ' ');
}

}  // namespace

std::string cycle_of(const net::CompiledNet& net) {
  return net.cycle >= 0 ? net.transition_ids[static_cast<std::size_t>(net.cycle)] : std::string();
}

DurationFigures DurationFigures::of(std::vector<double> durations) {
  DurationFigures f;
  if (durations.empty()) return f;
  std::sort(durations.begin(), durations.end());
  f.count = durations.size();
  f.min_s = durations.front();
  f.max_s = durations.back();
  f.mean_s = std::accumulate(durations.begin(), durations.end(), 0.0) / static_cast<double>(f.count);
  // Nearest rank: the smallest duration that at least 95 % of them do not exceed.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(f.count)));
  f.p95_s = durations[std::max<std::size_t>(rank, 1) - 1];
  return f;
}

CellStatistics::CellStatistics(std::string cycle, double from_s)
    : cycle_(std::move(cycle)), from_s_(from_s), last_s_(from_s) {}

CellStatistics::CellStatistics(const CellStatistics& other)
    : cycle_(other.cycle_),
      from_s_(other.from_s_),
      last_s_(other.last_s_),
      places_(other.places_),
      devices_(other.devices_),
      transitions_(other.transitions_),
      cycle_firings_s_(other.cycle_firings_s_),
      net_(other.net_) {
  rebind();  // the resolved ids point into the other's maps
}

CellStatistics& CellStatistics::operator=(const CellStatistics& other) {
  if (this != &other) *this = CellStatistics(other);
  return *this;
}

void CellStatistics::use_net(const net::CompiledNet& net) {
  net_ = &net;
  rebind();
}

void CellStatistics::rebind() {
  place_of_id_.clear();
  transition_of_id_.clear();
  cycle_id_ = -1;
  if (net_ == nullptr) return;
  const net::CompiledNet& net = *net_;
  place_of_id_.assign(net.place_count(), nullptr);
  for (const auto& action : net.actions) {
    const net::PlaceId p = net.action_place[static_cast<std::size_t>(&action - net.actions.data())];
    Place& place = places_[net.place_ids[p]];
    place.device = action.device;
    place_of_id_[p] = &place;
  }
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    transition_of_id_.push_back(&transitions_[net.transition_ids[t]]);
    if (net.transition_ids[t] == cycle_) cycle_id_ = t;
  }
}

void CellStatistics::set_cycle(std::string transition) {
  cycle_ = std::move(transition);
  cycle_firings_s_.clear();
  rebind();
}

void CellStatistics::saw_time(double time_s) { last_s_ = std::max(last_s_, time_s); }

void CellStatistics::count_firing(Transition& transition, const std::string& name, double time_s) {
  saw_time(time_s);
  ++transition.firings;
  if (!cycle_.empty() && name == cycle_) cycle_firings_s_.push_back(time_s);
}

void CellStatistics::start(Place& place, std::uint64_t seq, double time_s) {
  saw_time(time_s);
  // A place runs one command at a time (an action place is a condition): a start over a running one ends it.
  if (place.running_seq != 0) end(place, place.running_seq, time_s);
  place.running_seq = seq;
  place.running_since_s = time_s;
  Device& device = devices_[place.device];
  ++device.commands;
  if (device.running++ == 0) device.busy_since_s = time_s;
}

void CellStatistics::end(Place& place, std::uint64_t seq, double time_s) {
  saw_time(time_s);
  if (place.running_seq == 0 || place.running_seq != seq) return;
  place.durations.push_back(std::max(0.0, time_s - place.running_since_s));
  place.running_seq = 0;
  Device& device = devices_[place.device];
  if (device.running > 0 && --device.running == 0) device.busy_s += std::max(0.0, time_s - device.busy_since_s);
}

void CellStatistics::fired(const std::string& transition, double time_s) {
  count_firing(transitions_[transition], transition, time_s);
}

void CellStatistics::command_started(const std::string& place, const std::string& device, std::uint64_t seq,
                                     double time_s) {
  Place& figures = places_[place];
  if (figures.running_seq == 0) figures.device = device;
  if (figures.device != device) {
    // Another net (a reload) bound the place to another device: what ran keeps its device.
    end(figures, figures.running_seq, time_s);
    figures.device = device;
  }
  start(figures, seq, time_s);
}

void CellStatistics::command_ended(const std::string& place, std::uint64_t seq, double time_s) {
  const auto it = places_.find(place);
  if (it == places_.end()) {
    saw_time(time_s);
    return;
  }
  end(it->second, seq, time_s);
}

void CellStatistics::record(const engine::EngineEvent& event) {
  if (net_ == nullptr) return;
  if (const auto* fire = std::get_if<engine::FiringEvent>(&event)) {
    if (fire->transition < transition_of_id_.size()) {
      saw_time(fire->time);
      ++transition_of_id_[fire->transition]->firings;
      if (static_cast<std::int64_t>(fire->transition) == cycle_id_) cycle_firings_s_.push_back(fire->time);
    }
  } else if (const auto* command = std::get_if<engine::CommandEvent>(&event)) {
    if (command->place < place_of_id_.size() && place_of_id_[command->place] != nullptr) {
      start(*place_of_id_[command->place], command->command_seq, command->time);
    }
  } else if (const auto* status = std::get_if<engine::StatusEvent>(&event)) {
    if (status->place < place_of_id_.size() && place_of_id_[status->place] != nullptr) {
      end(*place_of_id_[status->place], status->command_seq, status->time);
    }
  }
}

std::map<std::string, std::uint64_t> CellStatistics::running() const {
  std::map<std::string, std::uint64_t> out;
  for (const auto& [name, place] : places_) {
    if (place.running_seq != 0) out[name] = place.running_seq;
  }
  return out;
}

json CellStatistics::to_json(double now_s) const {
  const double to = to_s(now_s);
  const double span = std::max(0.0, to - from_s_);
  json places = json::array();
  for (const auto& [name, place] : places_) {
    json p = figures_json(DurationFigures::of(place.durations));
    p["place"] = name;
    p["device"] = place.device;
    p["running"] = place.running_seq != 0;
    places.push_back(std::move(p));
  }
  json devices = json::array();
  for (const auto& [name, device] : devices_) {
    const double busy = device.busy_s + (device.running > 0 ? std::max(0.0, to - device.busy_since_s) : 0.0);
    devices.push_back({{"device", name},
                       {"commands", device.commands},
                       {"busy_s", busy},
                       {"idle_s", std::max(0.0, span - busy)},
                       {"utilisation", span > 0 ? std::min(1.0, busy / span) : 0.0}});
  }
  json transitions = json::array();
  for (const auto& [name, transition] : transitions_) {
    transitions.push_back({{"transition", name}, {"firings", transition.firings}});
  }
  json cycle = nullptr;
  if (!cycle_.empty()) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < cycle_firings_s_.size(); ++i) gaps.push_back(cycle_firings_s_[i] - cycle_firings_s_[i - 1]);
    cycle = figures_json(DurationFigures::of(std::move(gaps)));
    cycle["transition"] = cycle_;
    cycle["firings"] = cycle_firings_s_.size();
    cycle["first_s"] = cycle_firings_s_.empty() ? json(nullptr) : json(cycle_firings_s_.front());
    cycle["last_s"] = cycle_firings_s_.empty() ? json(nullptr) : json(cycle_firings_s_.back());
  }
  return {{"from_s", from_s_},
          {"to_s", to},
          {"places", std::move(places)},
          {"devices", std::move(devices)},
          {"transitions", std::move(transitions)},
          {"cycle", std::move(cycle)}};
}

void CellStatistics::print(std::ostream& out, double now_s) const {
  const json j = to_json(now_s);
  const auto number = [](const json& v) { return v.is_null() ? std::string("-") : seconds(v.get<double>()); };
  out << "cell clock " << seconds(j["from_s"]) << " s to " << seconds(j["to_s"]) << " s ("
      << seconds(j["to_s"].get<double>() - j["from_s"].get<double>()) << " s)\n\n";
  out << column("action place", 28) << column("device", 18) << column("count", 7) << column("mean s", 10)
      << column("min s", 10) << column("max s", 10) << "p95 s\n";
  for (const auto& p : j["places"]) {
    out << column(p["place"], 28) << column(p["device"], 18) << column(std::to_string(p["count"].get<std::uint64_t>()), 7)
        << column(number(p["mean_s"]), 10) << column(number(p["min_s"]), 10) << column(number(p["max_s"]), 10)
        << number(p["p95_s"]) << (p["running"].get<bool>() ? "  (one running)" : "") << "\n";
  }
  out << "\n" << column("device", 18) << column("commands", 10) << column("busy s", 10) << column("idle s", 10)
      << "utilisation\n";
  for (const auto& d : j["devices"]) {
    char share[32];
    std::snprintf(share, sizeof share, "%.1f %%", 100 * d["utilisation"].get<double>());
    out << column(d["device"], 18) << column(std::to_string(d["commands"].get<std::uint64_t>()), 10)
        << column(seconds(d["busy_s"]), 10) << column(seconds(d["idle_s"]), 10) << share << "\n";
  }
  out << "\n" << column("transition", 28) << "firings\n";
  for (const auto& t : j["transitions"]) {
    out << column(t["transition"], 28) << t["firings"].get<std::uint64_t>() << "\n";
  }
  out << "\n";
  const json& cycle = j["cycle"];
  if (cycle.is_null()) {
    out << "cycle time: no cycle transition (the net declares no `cycle:`; choose one with --cycle T)\n";
    return;
  }
  out << "cycle time between successive firings of " << cycle["transition"].get<std::string>() << ": "
      << cycle["firings"].get<std::uint64_t>() << " firings";
  if (cycle["count"].get<std::uint64_t>() == 0) {
    out << ", no complete cycle\n";
    return;
  }
  out << ", " << cycle["count"].get<std::uint64_t>() << " cycles: mean " << number(cycle["mean_s"]) << " s, min "
      << number(cycle["min_s"]) << " s, max " << number(cycle["max_s"]) << " s, p95 " << number(cycle["p95_s"])
      << " s\n";
}

void CellStatistics::print_summary(std::ostream& out) const {
  if (cycle_.empty()) return;
  const json cycle = to_json(last_s_)["cycle"];
  const auto fixed2 = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", v);
    return std::string(text);
  };
  out << "summary: cycle " << cycle_ << ": " << cycle["firings"].get<std::uint64_t>() << " firings, ";
  if (cycle["count"].get<std::uint64_t>() == 0) {
    out << "no complete cycle\n";
    return;
  }
  out << fixed2(cycle["mean_s"]) << " s per cycle on the cell clock (mean of " << cycle["count"].get<std::uint64_t>()
      << "; min " << fixed2(cycle["min_s"]) << " s, max " << fixed2(cycle["max_s"]) << " s)\n";
}

}  // namespace cellnet::runtime
