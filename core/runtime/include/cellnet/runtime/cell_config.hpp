// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Cell configuration files (`configs/*.yaml`): which net, which device plugins, limits, the world.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/base/diagnostic.hpp"

namespace cellnet::runtime {

/// Where a device runs: a thread of the supervisor, or its own `cellnet device` process.
enum class DeviceMode { IN_PROCESS, PROCESS };

/// One device of the cell.
struct DeviceConfig {
  std::string name;             ///< the `device:` that action places name
  std::string plugin;           ///< a name looked up in plugin_dirs, or a path relative to the config file
  std::string backend = "sim";  ///< `sim` or `real`
  DeviceMode mode = DeviceMode::IN_PROCESS;
  std::map<std::string, std::string> params;
  /// Where each of `params` was written (its key), so a parameter the plugin refuses is named by its line.
  std::map<std::string, base::SourceLocation> param_where;
  base::SourceLocation where;
};

/// Timing limits of the supervisor.
struct Limits {
  /// A device (or the supervisor) silent this long is lost. A process that dies is seen at once (its liveness
  /// lock goes); this catches a hung one, and a shorter default reported starved threads of a loaded machine.
  double heartbeat_s = 1.0;
  double step_period_s = 0.01;  ///< how often devices are stepped
};

/// When the journal forces its records to disk (every record is written to the file at once either way).
struct JournalSyncPolicy {
  bool every = true;                 ///< `journal_sync: every`: fdatasync after each record
  std::uint32_t batch_records = 64;  ///< `batch`: fdatasync after this many records ...
  double batch_ms = 50;              ///< ... or this many milliseconds, whichever comes first
};

/// What carries a split cell's gate messages: shared-memory rings on one machine, or Cyclone DDS between machines.
enum class GateTransportKind { SHM, DDS };

/// `split:`: how the controllers of a cell run split by controller reach each other.
struct SplitSettings {
  GateTransportKind transport = GateTransportKind::SHM;
  std::uint32_t dds_domain = 0;  ///< `dds.domain`
  std::string dds_config;        ///< `dds.config`, resolved; empty for the loopback-only default
  /// A controller whose DDS liveliness lapses this long is lost (`controller_lost.NAME` on the others).
  double lease_s = 1.0;
};

/// `ros:`: the topics a ROS 2 node can read (marking, alarms, firings) and the signals it may write.
struct RosSettings {
  bool topics = false;           ///< `topics`: publish them (each controller of a split cell its own part)
  std::uint32_t domain = 0;      ///< `domain`: the DDS domain, ROS 2's ROS_DOMAIN_ID (0 by default, as ROS 2)
  std::string config;            ///< `config`, resolved; empty for the loopback-only default
  std::vector<std::string> writable;  ///< `ros_writable`: the external signals `rt/cellnet/CELL/signal` may set
  base::SourceLocation where;    ///< the `ros:` section, for messages about it
};

/// A whole cell configuration.
struct CellConfig {
  std::string file;
  std::string cell;  ///< the cell name: segment, control socket and `cellnet status CELL` use it
  std::string net;   ///< resolved against the config file
  std::vector<std::string> plugin_dirs;  ///< resolved against the config file
  std::vector<DeviceConfig> devices;
  Limits limits;
  std::string journal;  ///< resolved; empty when none
  JournalSyncPolicy journal_sync;
  std::string segment_mode = "0600";
  /// `control_group:`: the group that owns the control socket (then mode 0660), so its members use the live
  /// verbs without root; empty: the socket has the segment's mode and the cell's group.
  std::string control_group;
  unsigned control_gid = 0;  ///< control_group's gid, looked up when the file is read
  /// `trace.ring_events`: how many events the trace ring keeps for tracers that fall behind, a power of two
  /// from 64 to 65536 (each takes 64 bytes of the cell's shared memory).
  std::uint64_t trace_ring_events = 4096;
  bool autostart = false;
  bool allow_breakpoints = false;
  /// `allow_teach`: `cellnet teach` may send the devices commands outside the net (jogging an arm).
  bool allow_teach = false;
  std::map<std::string, std::string> world;  ///< simulation parameters, e.g. parts, time_scale
  double time_scale = 1.0;                   ///< world.time_scale: simulated seconds per wall second
  SplitSettings split;
  RosSettings ros;
};

/// A config, when it could be read, and every problem found.
struct CellConfigResult {
  std::optional<CellConfig> config;
  base::Diagnostics diagnostics;
  [[nodiscard]] bool ok() const { return config.has_value() && diagnostics.ok(); }
};

/// The index of the device named `name` in `devices`, if there is one.
std::optional<std::size_t> find_device(const std::vector<DeviceConfig>& devices, const std::string& name);

/// Reads a config file; each `overrides` entry is `KEY=VALUE`, KEY a dotted path into the file
/// (`world.parts=5`, `devices.vision.mode=process`, `limits.heartbeat_s=0.5`), applied before validation.
CellConfigResult load_cell_config(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from text (for tests and fuzzing); `file` names it in messages and anchors relative paths.
CellConfigResult parse_cell_config(const std::string& text, const std::string& file,
                                   const std::vector<std::string>& overrides = {});

}  // namespace cellnet::runtime
