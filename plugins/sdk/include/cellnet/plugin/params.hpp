// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file A device's parameters, declared once (name, type, default, help), and the one parser of a cell's
/// `params:` for them. The host reads the same table through the C ABI (describe_params) and refuses a misspelt
/// or ill-typed parameter at load time with the cell file's line; the device reads its typed values with it.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/plugin/device_abi.h"

namespace cellnet::plugin {

/// Parameters of a device or a command, by name, as text.
using Params = std::map<std::string, std::string>;

/// How a parameter's text is read (the C ABI's cellnet_param_type).
enum class ParamType : int {
  NUMBER = CELLNET_PARAM_NUMBER,
  INTEGER = CELLNET_PARAM_INTEGER,
  SECONDS = CELLNET_PARAM_SECONDS,
  BOOL = CELLNET_PARAM_BOOL,
  STRING = CELLNET_PARAM_STRING,
  PATH = CELLNET_PARAM_PATH,
  NUMBERS = CELLNET_PARAM_NUMBERS,
  CHOICE = CELLNET_PARAM_CHOICE,
};

/// One declared parameter; a name ending in ".*" declares a family (`duration.*` takes `duration.GRASP`).
struct ParamSpec {
  const char* name = "";
  ParamType type = ParamType::STRING;
  const char* default_value = nullptr;  ///< as a cell file writes it; nullptr: absent unless given
  const char* help = "";                ///< one line, for `cellnet device --describe`
  double min = -std::numeric_limits<double>::infinity();  ///< numbers, integers, seconds, list elements
  double max = std::numeric_limits<double>::infinity();
  std::uint32_t count = 0;      ///< NUMBERS: exactly this many (0: one or more)
  const char* choices = nullptr;  ///< CHOICE: the allowed words, separated by '|'
};

/// The word `--describe` prints for a type.
inline const char* param_type_name(ParamType type) {
  switch (type) {
    case ParamType::NUMBER: return "number";
    case ParamType::INTEGER: return "integer";
    case ParamType::SECONDS: return "seconds";
    case ParamType::BOOL: return "bool";
    case ParamType::STRING: return "string";
    case ParamType::PATH: return "path";
    case ParamType::NUMBERS: return "numbers";
    case ParamType::CHOICE: return "choice";
  }
  return "string";
}

/// One parameter's value, read as its spec declares it.
struct ParamValue {
  std::string text;             ///< as written; a PATH made absolute against the configuration's folder
  double number = 0;            ///< NUMBER, SECONDS, and INTEGER too
  std::int64_t integer = 0;     ///< INTEGER
  bool flag = false;            ///< BOOL
  std::vector<double> numbers;  ///< NUMBERS
};

/// Something wrong with one parameter: the key as the cell file writes it, and a message naming it.
struct ParamProblem {
  std::string key;
  std::string message;
};

/// The typed values of a device's declared parameters (given, or their defaults).
class ParamValues {
 public:
  /// True when `key` has a value: it was given, or its spec has a default.
  [[nodiscard]] bool has(std::string_view key) const { return values_.find(key) != values_.end(); }
  /// A NUMBER, SECONDS or INTEGER value.
  [[nodiscard]] double number(std::string_view key) const { return get(key).number; }
  /// An INTEGER value.
  [[nodiscard]] std::int64_t integer(std::string_view key) const { return get(key).integer; }
  /// A BOOL value.
  [[nodiscard]] bool flag(std::string_view key) const { return get(key).flag; }
  /// Any value's text (a STRING, PATH or CHOICE value is read this way).
  [[nodiscard]] const std::string& text(std::string_view key) const { return get(key).text; }
  /// A NUMBERS value.
  [[nodiscard]] const std::vector<double>& numbers(std::string_view key) const { return get(key).numbers; }
  /// The members given of a family: for `duration.*` and `duration.GRASP: 2`, "GRASP".
  [[nodiscard]] std::vector<std::string> members(std::string_view family) const {
    const std::string_view prefix = family.substr(0, family.size() - 1);  // "duration."
    std::vector<std::string> out;
    for (auto it = values_.lower_bound(prefix); it != values_.end() && it->first.starts_with(prefix); ++it) {
      out.push_back(it->first.substr(prefix.size()));
    }
    return out;
  }
  /// Records a value (the parser does this).
  void set(std::string key, ParamValue value) { values_[std::move(key)] = std::move(value); }

 private:
  [[nodiscard]] const ParamValue& get(std::string_view key) const {
    const auto it = values_.find(key);
    // Reading a parameter the table does not declare, or one without a default that was not given, is the
    // plugin's mistake: configure turns the exception into a refusal naming it.
    if (it == values_.end()) throw std::out_of_range("parameter '" + std::string(key) + "' has no value");
    return it->second;
  }
  std::map<std::string, ParamValue, std::less<>> values_;
};

/// What reading a cell's parameters against a table found: the values, and every problem (none when ok).
struct ParamsRead {
  ParamValues values;
  std::vector<ParamProblem> problems;
  [[nodiscard]] bool ok() const { return problems.empty(); }
  /// The problems' messages, separated by "; ".
  [[nodiscard]] std::string message() const {
    std::string out;
    for (const auto& p : problems) out += (out.empty() ? "" : "; ") + p.message;
    return out;
  }
};

namespace detail {

/// The whole of `text` as a finite number.
inline std::optional<double> whole_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

inline std::string shortest(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

/// The range a spec allows, as words: " from 1 to 500", " >= 0", or "".
inline std::string range_words(double low, double high) {
  const bool has_low = std::isfinite(low);
  const bool has_high = std::isfinite(high);
  if (has_low && has_high) return " from " + shortest(low) + " to " + shortest(high);
  if (has_low) return " >= " + shortest(low);
  if (has_high) return " <= " + shortest(high);
  return {};
}

/// A duration is never negative, and a larger one than this is a typo, not a wait.
constexpr double MAX_SECONDS = 1e12;

inline double lowest(const ParamSpec& spec) { return spec.type == ParamType::SECONDS ? std::max(spec.min, 0.0) : spec.min; }
inline double highest(const ParamSpec& spec) {
  return spec.type == ParamType::SECONDS ? std::min(spec.max, MAX_SECONDS) : spec.max;
}

/// What a value of `spec` must be, for messages: "a number from 1 to 500", "one of lathe, feeder".
inline std::string expectation(const ParamSpec& spec) {
  // The words leave out MAX_SECONDS: "a number of seconds >= 0", as a user thinks of a duration.
  const std::string range = range_words(lowest(spec), spec.max);
  switch (spec.type) {
    case ParamType::NUMBER: return "a number" + range;
    case ParamType::INTEGER: return "a whole number" + range;
    case ParamType::SECONDS: return "a number of seconds" + range;
    case ParamType::BOOL: return "true or false";
    case ParamType::STRING: return "text";
    case ParamType::PATH: return "a path";
    case ParamType::NUMBERS:
      return (spec.count == 0 ? std::string("numbers") : std::to_string(spec.count) + (spec.count == 1 ? " number" : " numbers")) +
             range + " separated by spaces or commas";
    case ParamType::CHOICE: {
      std::string words;
      for (const char* c = spec.choices ? spec.choices : ""; *c != '\0'; ++c) words += *c == '|' ? std::string(", ") : std::string(1, *c);
      return "one of " + words;
    }
  }
  return "text";
}

inline bool in_range(const ParamSpec& spec, double v) { return v >= lowest(spec) && v <= highest(spec); }

inline bool is_choice(const ParamSpec& spec, const std::string& text) {
  const std::string_view words = spec.choices ? spec.choices : "";
  for (std::size_t start = 0; start <= words.size();) {
    const std::size_t bar = std::min(words.find('|', start), words.size());
    if (words.substr(start, bar - start) == text) return true;
    start = bar + 1;
  }
  return false;
}

/// Fills `value` from `text` as `spec` declares; false when the text is not of that type.
inline bool read_typed(const ParamSpec& spec, const std::string& text, ParamValue& value) {
  value.text = text;
  switch (spec.type) {
    case ParamType::NUMBER:
    case ParamType::SECONDS: {
      const auto v = whole_number(text);
      if (!v || !in_range(spec, *v)) return false;
      value.number = *v;
      return true;
    }
    case ParamType::INTEGER: {
      if (text.empty()) return false;
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (end != text.c_str() + text.size() || errno == ERANGE || !in_range(spec, static_cast<double>(v))) return false;
      value.integer = v;
      value.number = static_cast<double>(v);
      return true;
    }
    case ParamType::BOOL:
      // The words the cell file's own switches take (`autostart: yes`).
      for (const char* yes : {"true", "yes", "on", "1"}) {
        if (text == yes) return value.flag = true;
      }
      for (const char* no : {"false", "no", "off", "0"}) {
        if (text == no) return true;
      }
      return false;
    case ParamType::STRING:
    case ParamType::PATH: return true;
    case ParamType::NUMBERS: {
      std::string word;
      for (std::size_t i = 0; i <= text.size(); ++i) {
        const char c = i < text.size() ? text[i] : ' ';
        if (c != ' ' && c != ',' && c != '\t') {
          word += c;
          continue;
        }
        if (word.empty()) continue;
        const auto v = whole_number(word);
        if (!v || !in_range(spec, *v)) return false;
        value.numbers.push_back(*v);
        word.clear();
      }
      return !value.numbers.empty() && (spec.count == 0 || value.numbers.size() == spec.count);
    }
    case ParamType::CHOICE: return is_choice(spec, text);
  }
  return false;
}

/// The declared name nearest to `key` within a third of its length, or "" (the did-you-mean of a misspelt key).
inline std::string nearest_name(const std::string& key, std::span<const ParamSpec> table) {
  std::string best;
  std::size_t best_cost = std::max<std::size_t>(1, (key.size() + 1) / 3) + 1;
  for (const auto& spec : table) {
    std::string name = spec.name;
    // A family is compared as the key would have been written in it: `durashun.GRASP` ~ `duration.GRASP`.
    if (name.ends_with(".*")) {
      const auto dot = key.find('.');
      name = name.substr(0, name.size() - 1) + (dot == std::string::npos ? "*" : key.substr(dot + 1));
    }
    // Levenshtein distance over two rows.
    std::vector<std::size_t> before(name.size() + 1), now(name.size() + 1);
    for (std::size_t j = 0; j <= name.size(); ++j) before[j] = j;
    for (std::size_t i = 1; i <= key.size(); ++i) {
      now[0] = i;
      for (std::size_t j = 1; j <= name.size(); ++j) {
        const std::size_t swap = before[j - 1] + (key[i - 1] == name[j - 1] ? 0 : 1);
        now[j] = std::min(swap, std::min(before[j], now[j - 1]) + 1);
      }
      before.swap(now);
    }
    if (before[name.size()] < best_cost && before[name.size()] < key.size()) {
      best_cost = before[name.size()];
      best = name;
    }
  }
  return best;
}

/// The spec `key` belongs to: its own, or its family's; nullptr when the table declares neither.
inline const ParamSpec* spec_of(const std::string& key, std::span<const ParamSpec> table) {
  for (const auto& spec : table) {
    if (key == spec.name) return &spec;
  }
  for (const auto& spec : table) {
    const std::string_view name = spec.name;
    if (name.ends_with(".*") && key.size() > name.size() - 1 && key.starts_with(name.substr(0, name.size() - 1))) {
      return &spec;
    }
  }
  return nullptr;
}

}  // namespace detail

/// Keys the host adds to every device's parameters (`backend`, `cell`, `config_dir`, `world.*`): never unknown.
inline bool is_host_param(std::string_view key) {
  return key == "backend" || key == "cell" || key == "config_dir" || key.starts_with("world.");
}

/// Reads one value `text` of parameter `key` as `spec` declares it; nullopt with `error` naming the key, the
/// type expected and the text when it is not of that type. Serves commands' parameters too.
inline std::optional<ParamValue> parse_value(const ParamSpec& spec, const std::string& key, const std::string& text,
                                             std::string& error) {
  ParamValue value;
  if (detail::read_typed(spec, text, value)) return value;
  error = "parameter '" + key + "' must be " + detail::expectation(spec) + ", not '" + text + "'";
  return std::nullopt;
}

/// Reads `params` against `table`: every key must be declared (or be a host key), every value of its type;
/// declared defaults fill what is not given. Every problem is reported, an unknown key with its nearest name.
inline ParamsRead check_params(std::span<const ParamSpec> table, const Params& params) {
  ParamsRead read;
  for (const auto& [key, text] : params) {
    const ParamSpec* spec = detail::spec_of(key, table);
    if (spec == nullptr) {
      if (is_host_param(key)) continue;
      const std::string near = detail::nearest_name(key, table);
      std::string hint;
      if (!near.empty()) {
        hint = " (did you mean '" + near + "'?)";
      } else if (table.empty()) {
        hint = " (this device takes no parameters)";
      } else {
        hint = " (`cellnet device --plugin LIB --describe` lists the parameters)";
      }
      read.problems.push_back({key, "unknown parameter '" + key + "'" + hint});
      continue;
    }
    std::string error;
    auto value = parse_value(*spec, key, text, error);
    if (!value) {
      read.problems.push_back({key, error});
      continue;
    }
    if (spec->type == ParamType::PATH && !value->text.empty() && std::filesystem::path(value->text).is_relative()) {
      if (const auto dir = params.find("config_dir"); dir != params.end()) {
        value->text = (std::filesystem::path(dir->second) / value->text).string();
      }
    }
    read.values.set(key, std::move(*value));
  }
  for (const auto& spec : table) {
    if (spec.default_value == nullptr || read.values.has(spec.name) || std::string_view(spec.name).ends_with(".*")) continue;
    std::string error;
    auto value = parse_value(spec, spec.name, spec.default_value, error);
    if (value) {
      read.values.set(spec.name, std::move(*value));
    } else {
      read.problems.push_back({spec.name, "the plugin's default: " + error});
    }
  }
  return read;
}

/// check_params for a device's configure: the values, or nullopt with `error` set to every problem.
inline std::optional<ParamValues> read_params(std::span<const ParamSpec> table, const Params& params,
                                              std::string& error) {
  auto read = check_params(table, params);
  if (!read.ok()) {
    error = read.message();
    return std::nullopt;
  }
  return std::move(read.values);
}

/// One table of several (a device's own parameters and those of the parts it is built from).
inline std::vector<ParamSpec> join_params(std::initializer_list<std::span<const ParamSpec>> parts) {
  std::vector<ParamSpec> out;
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

/// A spec as the C ABI carries it.
inline cellnet_param_spec to_c_spec(const ParamSpec& spec) {
  return cellnet_param_spec{spec.name,  static_cast<cellnet_param_type>(spec.type), spec.default_value, spec.help,
                            spec.min,   spec.max, spec.count, spec.choices};
}

/// A spec read back from the C ABI (the strings stay the plugin's: valid while it is loaded).
inline ParamSpec from_c_spec(const cellnet_param_spec& spec) {
  ParamSpec out;
  out.name = spec.name ? spec.name : "";
  out.type = static_cast<ParamType>(spec.type);
  out.default_value = spec.default_value;
  out.help = spec.help ? spec.help : "";
  out.min = spec.min;
  out.max = spec.max;
  out.count = spec.count;
  out.choices = spec.choices;
  return out;
}

}  // namespace cellnet::plugin
