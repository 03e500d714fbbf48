// SPDX-License-Identifier: Apache-2.0
// Parses the line-based signals script of `cellnet sim` (format documented in nets/README.md).
#include "cellnet/engine/sim_script.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cellnet/base/text_file.hpp"
#include "cellnet/net/gate.hpp"
#include "cellnet/base/suggest.hpp"

namespace cellnet::engine {
namespace {

std::vector<std::pair<std::string, int>> split_words(const std::string& line) {
  std::vector<std::pair<std::string, int>> words;
  std::size_t i = 0;
  while (i < line.size()) {
    if (line[i] == '#' && (i + 1 >= line.size() || line[i + 1] < '0' || line[i + 1] > '9')) break;  // comment
    if (line[i] == ' ' || line[i] == '\t' || line[i] == '\r') {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    words.emplace_back(line.substr(i, j - i), static_cast<int>(i) + 1);
    i = j;
  }
  return words;
}

std::optional<double> parse_number(const std::string& word) {
  std::istringstream in(word);
  in.imbue(std::locale::classic());
  double v = 0;
  in >> v;
  if (in.fail() || !in.eof() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<double> parse_seconds(const std::string& word) {
  const auto v = parse_number(word);
  if (!v || *v < 0) return std::nullopt;
  return v;
}

/// The values of `at T sample NAME V0 [V1 ...]` (words 4 on); false, with the problem told to `fail`, when one is
/// no number or none is given.
template <class Fail>
bool sample_values(const std::vector<std::pair<std::string, int>>& words, std::vector<double>& values, const Fail& fail) {
  if (!net::is_signal_name(words[3].first) || words[3].first.find('.') == std::string::npos) {
    fail(3, "'" + words[3].first + "' is not a sample name (DEVICE.SAMPLE)");
    return false;
  }
  if (words.size() < 5) {
    fail(4, "expected the sample's values after its name");
    return false;
  }
  for (std::size_t w = 4; w < words.size(); ++w) {
    const auto v = parse_number(words[w].first);
    if (!v) {
      fail(w, "'" + words[w].first + "' is not a number");
      return false;
    }
    values.push_back(*v);
  }
  return true;
}

}  // namespace

int CommandPattern::match(const std::string& device, const std::string& command, const std::string& place) const {
  if (text == "*") return 0;
  if (text.rfind("place:", 0) == 0) return text.substr(6) == place ? 3 : -1;
  if (text == device) return 1;
  if (text == device + "." + command) return 2;
  return -1;
}

SimScriptResult parse_sim_script(std::string_view text, const std::string& file) {
  SimScriptResult result;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    auto words = split_words(line);
    if (words.empty()) continue;
    auto where = [&](std::size_t w) {
      return base::SourceLocation{file, line_no, w < words.size() ? words[w].second : static_cast<int>(line.size()) + 1};
    };
    auto fail = [&](std::size_t w, const std::string& message) { result.diagnostics.error(where(w), message); };
    const std::string& verb = words[0].first;
    if (verb == "at") {
      if (words.size() < 3) {
        fail(0, "expected `at SECONDS set|clear SIGNAL`, `choose TRANSITION`, `ack ALARM` or `status PLACE done|failed`");
        continue;
      }
      auto at = parse_seconds(words[1].first);
      if (!at) {
        fail(1, "'" + words[1].first + "' is not a time in seconds (a number >= 0)");
        continue;
      }
      const std::string& what = words[2].first;
      TimedAction action{TimedAction::Kind::SET, *at, {}, CommandStatus::DONE, where(2), {}};
      std::size_t expected = 4;
      if (what == "set") {
        action.kind = TimedAction::Kind::SET;
      } else if (what == "clear") {
        action.kind = TimedAction::Kind::CLEAR;
      } else if (what == "choose") {
        action.kind = TimedAction::Kind::CHOOSE;
      } else if (what == "ack") {
        action.kind = TimedAction::Kind::ACK;
      } else if (what == "status") {
        action.kind = TimedAction::Kind::STATUS;
        expected = 5;
      } else if (what == "sample") {
        action.kind = TimedAction::Kind::SAMPLE;
        expected = std::max<std::size_t>(4, words.size());
      } else {
        fail(2, "unknown action '" + what + "' (expected set, clear, choose, ack, status or sample)");
        continue;
      }
      if (words.size() != expected) {
        fail(words.size() < expected ? words.size() : expected,
             words.size() < expected ? "missing name after '" + what + "'" : "unexpected words at the end of the line");
        continue;
      }
      action.name = words[3].first;
      action.where = where(3);
      if ((action.kind == TimedAction::Kind::SET || action.kind == TimedAction::Kind::CLEAR ||
           action.kind == TimedAction::Kind::ACK) &&
          !net::parse_gate(action.name)) {
        fail(3, "'" + action.name + "' is not a signal name");
        continue;
      }
      if (action.kind == TimedAction::Kind::SAMPLE && !sample_values(words, action.values, fail)) continue;
      if (action.kind == TimedAction::Kind::STATUS) {
        if (words[4].first == "done") {
          action.status = CommandStatus::DONE;
        } else if (words[4].first == "failed") {
          action.status = CommandStatus::FAILED;
        } else {
          fail(4, "status must be done or failed, not '" + words[4].first + "'");
          continue;
        }
      }
      result.script.timed.push_back(action);
    } else if (verb == "auto" || verb == "never") {
      AutoStatus rule;
      rule.where = where(0);
      const std::size_t min_words = verb == "auto" ? 3 : 2;
      if (words.size() < min_words || words.size() > min_words + (verb == "auto" ? 1 : 0)) {
        fail(0, verb == "auto" ? "expected `auto PATTERN SECONDS [done|failed]`" : "expected `never PATTERN`");
        continue;
      }
      rule.pattern.text = words[1].first;
      if (verb == "auto") {
        rule.delay = parse_seconds(words[2].first);
        if (!rule.delay) {
          fail(2, "'" + words[2].first + "' is not a delay in seconds (a number >= 0)");
          continue;
        }
        if (words.size() == 4) {
          if (words[3].first == "failed") {
            rule.status = CommandStatus::FAILED;
          } else if (words[3].first != "done") {
            fail(3, "status must be done or failed, not '" + words[3].first + "'");
            continue;
          }
        }
      }
      result.script.autos.push_back(rule);
    } else if (verb == "on") {
      // on PATTERN [#N] set|clear SIGNAL
      CommandTrigger trigger;
      trigger.where = where(0);
      std::size_t w = 1;
      if (words.size() < 4) {
        fail(0, "expected `on PATTERN [#N] set|clear SIGNAL`");
        continue;
      }
      trigger.pattern.text = words[w++].first;
      if (words[w].first.size() > 1 && words[w].first[0] == '#') {
        const std::string n = words[w].first.substr(1);
        char* end = nullptr;
        const unsigned long long v = std::strtoull(n.c_str(), &end, 10);
        if (end == n.c_str() || *end != '\0' || v == 0) {
          fail(w, "'" + words[w].first + "' is not an occurrence like #3");
          continue;
        }
        trigger.nth = v;
        ++w;
      }
      if (words.size() != w + 2) {
        fail(w, "expected set|clear SIGNAL");
        continue;
      }
      if (words[w].first != "set" && words[w].first != "clear") {
        fail(w, "expected set or clear, not '" + words[w].first + "'");
        continue;
      }
      trigger.set = words[w].first == "set";
      trigger.signal = words[w + 1].first;
      if (!net::is_signal_name(trigger.signal)) {
        fail(w + 1, "'" + trigger.signal + "' is not a signal name");
        continue;
      }
      result.script.triggers.push_back(trigger);
    } else {
      fail(0, "unknown line '" + verb + "' (expected at, auto, never or on)");
    }
  }
  return result;
}

SimScriptResult read_sim_script(const std::string& path) {
  return base::parse_text_file<SimScriptResult>(path, "signals script", parse_sim_script);
}

base::Diagnostics check_sim_script(const SimScript& script, const net::CompiledNet& net) {
  base::Diagnostics diag;
  std::vector<std::string> signal_names;
  for (const auto& s : net.signals) signal_names.push_back(s.name);
  auto no_signal = [&](const base::SourceLocation& where, const std::string& name) {
    diag.error(where, "the net has no signal '" + name + "'" + base::did_you_mean(name, signal_names));
  };
  for (const auto& a : script.timed) {
    switch (a.kind) {
      case TimedAction::Kind::SET:
      case TimedAction::Kind::CLEAR:
      case TimedAction::Kind::ACK:
        if (net.find_signal(a.name) < 0) {
          no_signal(a.where, a.name);
        } else if (a.kind != TimedAction::Kind::ACK && net.is_derived(static_cast<net::SignalId>(net.find_signal(a.name)))) {
          diag.error(a.where, "'" + a.name + "' is a derived signal: set its inputs (or `sample` what it compares)");
        }
        break;
      case TimedAction::Kind::CHOOSE:
        if (net.find_transition(a.name) < 0) diag.error(a.where, "the net has no transition '" + a.name + "'");
        break;
      case TimedAction::Kind::SAMPLE:
        if (net.sample_index.count(a.name) == 0) {
          diag.error(a.where, "no derived signal of the net compares sample '" + a.name + "' (DEVICE.SAMPLE)");
        }
        break;
      case TimedAction::Kind::STATUS: {
        const auto p = net.find_place(a.name);
        if (p < 0 || net.place_action[static_cast<std::size_t>(p)] < 0) {
          diag.error(a.where, "the net has no action place '" + a.name + "'");
        }
        break;
      }
    }
  }
  for (const auto& t : script.triggers) {
    if (net.find_signal(t.signal) < 0) no_signal(t.where, t.signal);
  }
  return diag;
}

}  // namespace cellnet::engine
