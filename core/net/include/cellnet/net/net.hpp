// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The net as written by a user: places, transitions, arcs, gates and action bindings (paper section 2).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/base/diagnostic.hpp"

namespace cellnet::net {

/// Firing rule family (DESIGN.md "Semantics"): `CE` keeps capacities (paper eq. 1), `PT` drops them.
enum class Semantics { CE, PT };

/// How ties between enabled transitions that share an input place are broken after priority.
enum class Policy { FIRST, ROUND_ROBIN, RANDOM, EXTERNAL };

/// Capacity meaning "no bound" (PT nets, or a CE place declared `capacity: unbounded`).
inline constexpr std::uint32_t UNBOUNDED = UINT32_MAX;

/// An optional drawing position (PNML graphics), kept so import and export round-trip.
struct Position {
  double x = 0;
  double y = 0;
};

/// What the supervisor does with the alarms of an action place (`on_alarm:` of the place; paper Fig. 19).
enum class OnAlarm {
  DEFAULT,    ///< the net processes an alarm it has a branch for (a permissive gate), else STOP_CELL
  NET,        ///< the net processes it whatever it has: the supervisor stops no device
  STOP_CELL,  ///< every active device of the cell is stopped and the cell waits for `cellnet ack`
};

/// What the engine tells a device when a token enters an action place.
struct ActionBinding {
  std::string device;                         ///< device name in the cell (arm, hand, vision, mobile, timer, ...)
  std::string command;                        ///< the subtask (MOVE, GRASP, identify, wait, ...)
  std::string program;                        ///< sequence-program file, resolved against the net file
  std::string positions;                      ///< position-data file, resolved against the net file
  std::map<std::string, std::string> params;  ///< free parameters passed through to the device
  std::optional<double> timeout_s;            ///< alarm when the command has not ended after this long
  std::string alarm;                          ///< alarm signal raised on timeout (default `timeout:PLACE`)
  OnAlarm on_alarm = OnAlarm::DEFAULT;        ///< the place's `on_alarm:`, for its failed:/timeout: alarms
  base::SourceLocation where;
};

/// A place: a condition (capacity 1), a resource (capacity k), or a macro standing for a subnet.
struct Place {
  std::string id;
  std::string label;  ///< human name, e.g. "Movement to station"
  std::uint32_t tokens = 0;
  std::uint32_t capacity = 1;
  std::optional<ActionBinding> action;
  std::string subnet;      ///< non-empty for a macro place: the subnet file, relative to this net's file
  std::string controller;  ///< which controller owns it (for decomposition), empty when unassigned
  bool mutex = false;      ///< guards a shared variable (paper Fig. 18)
  std::optional<Position> position;
  base::SourceLocation where;
};

/// One arc between a transition and a place, with its weight.
struct Arc {
  std::string place;
  std::uint32_t weight = 1;
  base::SourceLocation where;
};

/// A gate as written: a signal name, or `place:P`, `done:P`, `failed:P`, `timeout:P` (see gate.hpp).
struct GateRef {
  std::string text;
  base::SourceLocation where;
};

/// A transition: an event, with its input, output and read arcs and its permissive and inhibitive gates.
struct Transition {
  std::string id;
  std::string label;
  std::vector<Arc> inputs;
  std::vector<Arc> outputs;
  std::vector<Arc> reads;  ///< must be marked, stays marked (a side loop in PNML)
  std::vector<GateRef> permissive;
  std::vector<GateRef> inhibitive;
  int priority = 0;  ///< higher wins a conflict
  std::string controller;
  std::optional<Position> position;
  base::SourceLocation where;
};

/// Entry and exit places of a subnet that refines a macro place (paper Fig. 2, 4c).
struct Interface {
  std::vector<std::string> entry;
  std::vector<std::string> exit;
  base::SourceLocation where;
};

/// Largest value of a shared variable, in doubles (ipc::max_variable_size / 8).
inline constexpr std::uint32_t MAX_VARIABLE_DOUBLES = 16;
/// Longest shared variable name, qualified (ipc::max_variable_name).
inline constexpr std::size_t MAX_VARIABLE_NAME = 47;

/// A shared variable (paper Fig. 18): guarded by a mutex place, or written by one device only.
struct SharedVariable {
  std::string name;          ///< qualified like place ids after expansion (`to_station/subgoal`)
  std::uint32_t doubles = 0;  ///< value size, 1..MAX_VARIABLE_DOUBLES
  std::string mutex;         ///< the mutex place whose token grants writing, or "" when `writer` is set
  std::string writer;        ///< the one device that may write, or "" when `mutex` is set
  base::SourceLocation where;
};

/// How a property of the `properties:` section is meant: its condition never holds, always holds, or holds in
/// some reachable marking.
enum class PropertyKind { NEVER, ALWAYS, REACHABLE };

/// A named property as written; the condition's text is parsed by net/condition.hpp (issue 18).
struct PropertyDecl {
  std::string name;
  PropertyKind kind = PropertyKind::NEVER;
  std::string condition;        ///< the text, in the grammar of nets/README.md "Properties"
  base::SourceLocation where;   ///< of the property's entry
  base::SourceLocation text_at; ///< of the condition text's first character
};

/// A derived signal as written (`derived:` of a net file, the paper's sensing function): a name and a boolean
/// expression over signals and sample values, in the condition grammar (nets/README.md "Derived signals").
struct DerivedSignalDecl {
  std::string name;
  std::string expression;
  base::SourceLocation where;     ///< of the name
  base::SourceLocation text_at;   ///< of the expression's first character
};

/// One entry of a net file's `layout:` section: where to draw a place or transition (its id as expanded).
struct LayoutEntry {
  std::string id;
  Position at;
  base::SourceLocation where;
};

/// A macro place that was expanded into its subnet: its elements are named `ID/...`.
struct ExpandedMacro {
  std::string id;      ///< qualified like its elements: `loading`, `loading/grasp` for one inside a subnet
  std::string subnet;  ///< the subnet file it was expanded from
};

/// A whole net file after reading (macros not yet expanded) or after expansion (no macro place left).
struct Net {
  std::string name;
  std::string file;  ///< path the net was read from, as given
  Semantics semantics = Semantics::CE;
  bool semantics_given = false;  ///< false when the file left it to the default
  Policy policy = Policy::FIRST;
  std::uint64_t seed = 0;
  std::vector<Place> places;
  std::vector<Transition> transitions;
  std::vector<SharedVariable> variables;
  std::vector<PropertyDecl> properties;  ///< the `properties:` section (issue 18); a subnet's are not carried over
  std::vector<DerivedSignalDecl> derived;  ///< the `derived:` section; a subnet's join its parent's (signals are global)
  std::optional<Interface> interface;  ///< present when the net is written to be used as a subnet
  std::vector<ExpandedMacro> macros;   ///< after expansion: the macro places it replaced, each before its inner ones
  /// The `layout:` section (a subnet's qualified into its parent's): applied to the elements' `position` after
  /// expansion, where it overrides a `position:` of the element's own.
  std::vector<LayoutEntry> layout;
  /// The transition whose successive firings measure the cell's cycle time (`cycle:`), or "" when none.
  std::string cycle;
  base::SourceLocation cycle_where;
  base::SourceLocation where;

  /// The place with this id, or nullptr.
  [[nodiscard]] const Place* find_place(const std::string& id) const;
  /// The transition with this id, or nullptr.
  [[nodiscard]] const Transition* find_transition(const std::string& id) const;
};

/// Name of a semantics as written in files and on the command line ("ce", "pt").
const char* to_string(Semantics semantics);
/// Name of a policy as written in files ("first", "round-robin", "random", "external").
const char* to_string(Policy policy);
/// Parses "ce" or "pt".
std::optional<Semantics> parse_semantics(const std::string& text);
/// Name of a property kind as written in files ("never", "always", "reachable").
const char* to_string(PropertyKind kind);
/// Parses a policy name.
std::optional<Policy> parse_policy(const std::string& text);

}  // namespace cellnet::net
