// SPDX-License-Identifier: Apache-2.0
// Reads and validates a cell configuration, with `--set KEY=VALUE` overrides applied to the YAML tree.
#include "cellnet/runtime/cell_config.hpp"

#include <grp.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <regex>
#include <set>
#include <sstream>

#include "cellnet/base/paths.hpp"
#include "cellnet/base/text_file.hpp"
#include "cellnet/base/yaml_marks.hpp"
#include "cellnet/net/gate.hpp"

namespace cellnet::runtime {
namespace {

base::SourceLocation loc(const std::string& file, const YAML::Node& n) {
  return base::yaml_location(file, n);
}
using base::check_keys;

std::optional<double> to_number(const std::string& text) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double v = 0;
  in >> v;
  if (in.fail() || !in.eof() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// Applies KEY=VALUE to the tree. A sequence step is an index or, for lists of mappings with `name`, a name.
bool apply_override(YAML::Node root, const std::string& assignment, std::string& error) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    error = "--set '" + assignment + "': expected KEY=VALUE, e.g. world.parts=5";
    return false;
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> steps;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) steps.push_back(part);
  // yaml-cpp nodes are handles: walk with fresh handles, never by assigning one node to another.
  std::vector<YAML::Node> path{root};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    YAML::Node current = path.back();
    std::string step = steps[i];
    // A device's parameters are one flat mapping whose keys hold dots (`modbus.port`): after `params` the
    // rest of the key is one name, `devices.lathe.params.modbus.port=1502`.
    if (i > 0 && steps[i - 1] == "params") {
      for (std::size_t k = i + 1; k < steps.size(); ++k) step += "." + steps[k];
      i = steps.size() - 1;
    }
    const bool last = i + 1 == steps.size();
    if (current.IsSequence()) {
      std::optional<std::size_t> index;
      for (std::size_t k = 0; k < current.size(); ++k) {
        if (current[k].IsMap() && current[k]["name"] && current[k]["name"].Scalar() == step) index = k;
      }
      if (!index && !step.empty() && std::all_of(step.begin(), step.end(), ::isdigit)) {
        index = static_cast<std::size_t>(std::stoul(step));
      }
      if (!index || *index >= current.size()) {
        error = "--set " + key + ": no entry '" + step + "' in the list";
        return false;
      }
      if (last) {
        error = "--set " + key + ": cannot replace a whole list entry";
        return false;
      }
      path.push_back(current[*index]);
      continue;
    }
    if (!current.IsMap() && !current.IsNull()) {
      error = "--set " + key + ": '" + steps[i - 1] + "' is a value, not a section";
      return false;
    }
    if (last) {
      current[step] = value;
      return true;
    }
    if (!current[step]) current[step] = YAML::Node(YAML::NodeType::Map);
    path.push_back(current[step]);
  }
  return true;
}

class ConfigParser {
 public:
  ConfigParser(std::string file, base::Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}

  CellConfig parse(const YAML::Node& root) {
    CellConfig c;
    c.file = file_;
    if (!root.IsMap()) {
      diag_.error(loc(file_, root), "a cell configuration is a mapping with `cell:`, `net:` and `devices:`");
      return c;
    }
    check_keys(file_, root, "cell configuration",
               {"cell", "net", "plugin_dirs", "devices", "limits", "journal", "journal_sync", "segment",
                "trace", "autostart", "breakpoints", "allow_breakpoints", "world", "split",
                "allow_teach", "control_group", "ros"},
               diag_);
    if (auto n = root["cell"]) c.cell = text(n, "`cell`");
    if (c.cell.empty()) {
      diag_.error(loc(file_, root),
                  "`cell:` is missing: name the cell (it names the segment and control socket)");
    } else if (!std::regex_match(c.cell, std::regex("[A-Za-z0-9_-]{1,48}"))) {
      // The name becomes the segment's and the control socket's file name.
      diag_.error(loc(file_, root["cell"]),
                  "cell name '" + c.cell + "' must be 1 to 48 letters, digits, '_' or '-'");
    }
    if (auto n = root["net"]) {
      c.net = path(n, "`net`");
    } else {
      diag_.error(loc(file_, root), "`net:` is missing: name the net file the cell runs");
    }
    if (auto n = root["plugin_dirs"]) {
      if (!n.IsSequence()) {
        diag_.error(loc(file_, n), "`plugin_dirs` must be a list of directories");
      } else {
        for (const auto& d : n) c.plugin_dirs.push_back(path(d, "plugin directory"));
      }
    }
    if (auto n = root["devices"]) parse_devices(n, c);
    if (auto n = root["limits"]) parse_limits(n, c.limits);
    if (auto n = root["journal"]) c.journal = path(n, "`journal`");
    if (auto n = root["journal_sync"]) parse_journal_sync(n, c.journal_sync);
    if (auto n = root["segment"]) {
      if (n.IsMap()) {
        check_keys(file_, n, "`segment`", {"mode"}, diag_);
        if (auto m = n["mode"]) {
          c.segment_mode = text(m, "`segment.mode`");
          if (!std::regex_match(c.segment_mode, std::regex("0?[0-7]{3}"))) {
            diag_.error(loc(file_, m), "`segment.mode` must be an octal file mode like 0600 or 0660");
          }
        }
      } else {
        diag_.error(loc(file_, n), "`segment` must be a mapping, e.g. {mode: \"0660\"}");
      }
    }
    if (auto n = root["control_group"]) parse_control_group(n, c);
    if (auto n = root["trace"]) parse_trace(n, c);
    if (auto n = root["split"]) parse_split(n, c.split);
    if (auto n = root["ros"]) parse_ros(n, c.ros);
    if (auto n = root["autostart"]) c.autostart = boolean(n, "`autostart`");
    if (auto n = root["breakpoints"]) c.allow_breakpoints = boolean(n, "`breakpoints`");
    // The name DESIGN.md and `cellnet trace --break` use; `breakpoints` stays accepted.
    if (auto n = root["allow_breakpoints"]) c.allow_breakpoints = boolean(n, "`allow_breakpoints`");
    if (auto n = root["allow_teach"]) c.allow_teach = boolean(n, "`allow_teach`");
    if (auto n = root["world"]) {
      if (!n.IsMap()) {
        diag_.error(loc(file_, n), "`world` must be a mapping of simulation parameters");
      } else {
        for (const auto& kv : n) {
          if (kv.second.IsScalar()) {
            c.world[kv.first.Scalar()] = kv.second.Scalar();
          } else {
            diag_.error(loc(file_, kv.second),
                        "world parameter '" + kv.first.Scalar() + "' must be a single value");
          }
        }
        if (auto ts = n["time_scale"]) {
          auto v = number(ts, "`world.time_scale`");
          if (v && *v <= 0) diag_.error(loc(file_, ts), "`world.time_scale` must be positive");
          if (v && *v > 0) c.time_scale = *v;
        }
      }
    }
    return c;
  }

 private:
  std::string text(const YAML::Node& n, const std::string& what) {
    if (!n.IsScalar()) {
      diag_.error(loc(file_, n), what + " must be a single value");
      return {};
    }
    return n.Scalar();
  }
  std::string path(const YAML::Node& n, const std::string& what) {
    const std::string t = text(n, what);
    if (t.empty()) return t;
    return base::resolve_relative(file_, t);
  }
  std::optional<double> number(const YAML::Node& n, const std::string& what) {
    const std::string t = text(n, what);
    auto v = to_number(t);
    if (!v && !t.empty()) diag_.error(loc(file_, n), what + " must be a number, not '" + t + "'");
    return v;
  }
  bool boolean(const YAML::Node& n, const std::string& what) {
    const std::string t = text(n, what);
    if (t == "true" || t == "yes" || t == "on" || t == "1") return true;
    if (t == "false" || t == "no" || t == "off" || t == "0") return false;
    diag_.error(loc(file_, n), what + " must be true or false, not '" + t + "'");
    return false;
  }

  /// The group is looked up now, so a name this machine does not know is refused at its line.
  void parse_control_group(const YAML::Node& n, CellConfig& c) {
    c.control_group = text(n, "`control_group`");
    if (c.control_group.empty()) return;
    struct group entry {};
    struct group* found = nullptr;
    std::vector<char> buffer(16384);
    if (::getgrnam_r(c.control_group.c_str(), &entry, buffer.data(), buffer.size(), &found) != 0 ||
        found == nullptr) {
      diag_.error(loc(file_, n), "`control_group`: no group '" + c.control_group +
                                     "' on this machine (make it with groupadd, or leave the key out)");
      return;
    }
    c.control_gid = static_cast<unsigned>(found->gr_gid);
  }

  void parse_devices(const YAML::Node& n, CellConfig& c) {
    if (!n.IsSequence()) {
      diag_.error(loc(file_, n), "`devices` must be a list");
      return;
    }
    std::set<std::string> names;
    for (const auto& d : n) {
      if (!d.IsMap()) {
        diag_.error(loc(file_, d), "a device is a mapping with `name:` and `plugin:`");
        continue;
      }
      check_keys(file_, d, "device", {"name", "plugin", "backend", "mode", "params"}, diag_);
      DeviceConfig dev;
      dev.where = loc(file_, d);
      if (auto v = d["name"]) dev.name = text(v, "device `name`");
      if (dev.name.empty()) {
        diag_.error(dev.where, "device has no `name`");
      } else if (!names.insert(dev.name).second) {
        diag_.error(dev.where, "duplicate device name '" + dev.name + "'");
      }
      if (auto v = d["plugin"]) {
        dev.plugin = text(v, "device `plugin`");
      } else {
        dev.plugin = dev.name;
      }
      if (auto v = d["backend"]) {
        dev.backend = text(v, "`backend`");
        if (dev.backend != "sim" && dev.backend != "real") {
          diag_.error(loc(file_, v), "unknown backend '" + dev.backend + "' (expected sim or real)");
        }
      }
      if (auto v = d["mode"]) {
        const std::string m = text(v, "`mode`");
        if (m == "in_process") {
          dev.mode = DeviceMode::IN_PROCESS;
        } else if (m == "process") {
          dev.mode = DeviceMode::PROCESS;
        } else {
          diag_.error(loc(file_, v), "unknown mode '" + m + "' (expected in_process or process)");
        }
      }
      if (auto v = d["params"]) {
        if (!v.IsMap()) {
          diag_.error(loc(file_, v), "`params` must be a mapping of names to values");
        } else {
          for (const auto& kv : v) {
            if (kv.second.IsScalar()) {
              dev.params[kv.first.Scalar()] = kv.second.Scalar();
              dev.param_where[kv.first.Scalar()] = loc(file_, kv.first);
            } else {
              diag_.error(loc(file_, kv.second),
                          "parameter '" + kv.first.Scalar() + "' must be a single value");
            }
          }
        }
      }
      c.devices.push_back(std::move(dev));
    }
  }

  /// `journal_sync: every`, `journal_sync: batch`, or `journal_sync: {batch_records: 64, batch_ms: 50}`.
  void parse_journal_sync(const YAML::Node& n, JournalSyncPolicy& policy) {
    if (n.IsScalar()) {
      const std::string mode = n.Scalar();
      if (mode == "every" || mode == "batch") {
        policy.every = mode == "every";
      } else {
        diag_.error(loc(file_, n), "unknown journal_sync '" + mode +
                                       "' (expected every, batch, or {batch_records: N, batch_ms: M})");
      }
      return;
    }
    if (!n.IsMap()) {
      diag_.error(loc(file_, n), "`journal_sync` must be every, batch, or {batch_records: N, batch_ms: M}");
      return;
    }
    check_keys(file_, n, "`journal_sync`", {"batch_records", "batch_ms"}, diag_);
    policy.every = false;
    if (auto v = n["batch_records"]) {
      auto x = number(v, "`journal_sync.batch_records`");
      if (x && (*x < 1 || *x > 1e6 || *x != static_cast<double>(static_cast<std::uint32_t>(*x)))) {
        diag_.error(loc(file_, v), "`journal_sync.batch_records` must be a whole number from 1 to 1000000");
      } else if (x) {
        policy.batch_records = static_cast<std::uint32_t>(*x);
      }
    }
    if (auto v = n["batch_ms"]) {
      auto x = number(v, "`journal_sync.batch_ms`");
      if (x && !(*x > 0 && *x <= 60000)) {
        diag_.error(loc(file_, v), "`journal_sync.batch_ms` must be more than 0 and at most 60000");
      } else if (x) {
        policy.batch_ms = *x;
      }
    }
  }

  void parse_trace(const YAML::Node& n, CellConfig& c) {
    if (!n.IsMap()) {
      diag_.error(loc(file_, n), "`trace` must be a mapping, e.g. {ring_events: 16384}");
      return;
    }
    check_keys(file_, n, "`trace`", {"ring_events"}, diag_);
    if (auto v = n["ring_events"]) {
      const auto x = number(v, "`trace.ring_events`");
      const auto events = x ? static_cast<std::uint64_t>(*x) : 0;
      if (x && (*x < 64 || *x > 65536 || static_cast<double>(events) != *x || (events & (events - 1)) != 0)) {
        diag_.error(loc(file_, v), "`trace.ring_events` must be a power of two from 64 to 65536");
      } else if (x) {
        c.trace_ring_events = events;
      }
    }
  }

  /// `split: {transport: shm|dds, dds: {domain: N, config: FILE}, lease_s: S}`.
  void parse_split(const YAML::Node& n, SplitSettings& split) {
    if (!n.IsMap()) {
      diag_.error(loc(file_, n), "`split` must be a mapping, e.g. {transport: dds, dds: {domain: 7}}");
      return;
    }
    check_keys(file_, n, "`split`", {"transport", "dds", "lease_s"}, diag_);
    if (auto v = n["transport"]) {
      const std::string t = text(v, "`split.transport`");
      if (t == "dds") {
        split.transport = GateTransportKind::DDS;
      } else if (t != "shm") {
        diag_.error(loc(file_, v), "unknown `split.transport` '" + t + "' (expected shm or dds)");
      }
    }
    if (auto v = n["lease_s"]) {
      const auto x = number(v, "`split.lease_s`");
      if (x && (*x < 0.05 || *x > 3600)) diag_.error(loc(file_, v), "`split.lease_s` must be from 0.05 to 3600");
      if (x && *x >= 0.05 && *x <= 3600) split.lease_s = *x;
    }
    const YAML::Node dds = n["dds"];
    if (!dds) return;
    if (!dds.IsMap()) {
      diag_.error(loc(file_, dds), "`split.dds` must be a mapping, e.g. {domain: 7, config: dds.xml}");
      return;
    }
    check_keys(file_, dds, "`split.dds`", {"domain", "config"}, diag_);
    if (auto v = dds["domain"]) dds_domain(v, "`split.dds.domain`", split.dds_domain);
    if (auto v = dds["config"]) split.dds_config = path(v, "`split.dds.config`");
  }

  /// A DDS domain id into `out`.
  void dds_domain(const YAML::Node& v, const std::string& what, std::uint32_t& out) {
    // Cyclone maps a domain to UDP ports 7400 + 250 * domain, which must stay below 65536.
    const auto x = number(v, what);
    if (x && (*x < 0 || *x > 230 || std::floor(*x) != *x)) {
      diag_.error(loc(file_, v), what + " must be a whole number from 0 to 230");
    } else if (x) {
      out = static_cast<std::uint32_t>(*x);
    }
  }

  /// `ros: {topics: true, domain: N, config: FILE, ros_writable: [SIGNAL, ...]}`.
  void parse_ros(const YAML::Node& n, RosSettings& ros) {
    ros.where = loc(file_, n);
    if (!n.IsMap()) {
      diag_.error(loc(file_, n), "`ros` must be a mapping, e.g. {topics: true, ros_writable: [start]}");
      return;
    }
    check_keys(file_, n, "`ros`", {"topics", "domain", "config", "ros_writable"}, diag_);
    if (auto v = n["topics"]) ros.topics = boolean(v, "`ros.topics`");
    if (auto v = n["domain"]) dds_domain(v, "`ros.domain`", ros.domain);
    if (auto v = n["config"]) ros.config = path(v, "`ros.config`");
    if (auto v = n["ros_writable"]) {
      if (!v.IsSequence()) {
        diag_.error(loc(file_, v), "`ros.ros_writable` must be a list of signal names, e.g. [start, reset]");
        return;
      }
      for (const auto& s : v) ros.writable.push_back(text(s, "a `ros.ros_writable` entry"));
    }
  }

  void parse_limits(const YAML::Node& n, Limits& limits) {
    if (!n.IsMap()) {
      diag_.error(loc(file_, n), "`limits` must be a mapping");
      return;
    }
    check_keys(file_, n, "`limits`", {"heartbeat_s", "step_period_s"}, diag_);
    auto positive = [&](const char* key, double& out) {
      if (auto v = n[key]) {
        auto x = number(v, std::string("`limits.") + key + "`");
        if (x && *x <= 0) diag_.error(loc(file_, v), std::string("`limits.") + key + "` must be positive");
        if (x && *x > 0) out = *x;
      }
    };
    positive("heartbeat_s", limits.heartbeat_s);
    positive("step_period_s", limits.step_period_s);
  }

  std::string file_;
  base::Diagnostics& diag_;
};

}  // namespace

CellConfigResult parse_cell_config(const std::string& text, const std::string& file,
                                   const std::vector<std::string>& overrides) {
  CellConfigResult result;
  try {
    YAML::Node root = YAML::Load(text);
    if (!root || root.IsNull()) {
      result.diagnostics.error(base::SourceLocation{file, 1, 1},
                               "the file is empty; a cell needs `cell:`, `net:` and `devices:`");
      return result;
    }
    for (const auto& o : overrides) {
      std::string error;
      if (!apply_override(root, o, error))
        result.diagnostics.error(base::SourceLocation{"command line", 0, 0}, error);
    }
    if (!result.diagnostics.ok()) return result;
    result.config = ConfigParser(file, result.diagnostics).parse(root);
  } catch (const YAML::Exception& e) {
    result.diagnostics.error(base::exception_location(file, e), "YAML: " + e.msg);
    result.config.reset();
  }
  return result;
}

std::optional<std::size_t> find_device(const std::vector<DeviceConfig>& devices, const std::string& name) {
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (devices[i].name == name) return i;
  }
  return std::nullopt;
}

CellConfigResult load_cell_config(const std::string& path, const std::vector<std::string>& overrides) {
  return base::parse_text_file<CellConfigResult>(
      path, "cell configuration",
      [&](const std::string& text, const std::string& file) { return parse_cell_config(text, file, overrides); });
}

}  // namespace cellnet::runtime
