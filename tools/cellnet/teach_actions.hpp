// SPDX-License-Identifier: Apache-2.0
#pragma once
// What an operator asks of `cellnet teach`: the keys of the interactive session and the lines of a
// `--script` file, read into one kind of action.

#include <optional>
#include <string>

namespace cellnet::cli {

/// One teach-in action.
struct TeachAction {
  enum class Op { JOG, JOINT_JOG, MODE, STEP, OPEN, CLOSE, RECORD, WHERE, QUIT } op = Op::WHERE;
  int axis = 0;        ///< JOG: 0 x, 1 y, 2 z (mm), 3 yaw (degrees), in the chosen frame; JOINT_JOG: joint 0..5
  double sign = 1;     ///< JOG, JOINT_JOG: +1 or -1
  double value = 0;    ///< STEP: the new step (mm, and degrees for yaw)
  bool joint_mode = false;  ///< MODE: joint mode (`r NAME` records joint angles) or tool mode (the pose)
  std::string name;    ///< RECORD: the position's name
  std::string text;    ///< how it was written (for the session's log)
};

/// Joints an articulated arm is jogged by (`j1` ... `j6`).
inline constexpr int teach_joint_count = 6;

/// Reads one script line: `x+`, `x-`, `y+`, `y-`, `z+`, `z-`, `yaw+`, `yaw-` (or the keys' names `right`,
/// `left`, `up`, `down`, `pageup`, `pagedown`), `j1+` ... `j6-` (one joint by the step, in degrees),
/// `joints` / `tool` (joint or tool mode, as the key `j` toggles them), `step MM`, `open`, `close`, `r NAME`
/// (or `record NAME`), `where`, `q` (or `quit`). Blank lines and `#` comments give nullopt with `error` empty;
/// anything else gives nullopt with `error` saying what is wrong.
std::optional<TeachAction> parse_teach_line(const std::string& line, std::string& error);

/// What the keys jog: the tool along the frame's axes, or (after `j`) one joint of an articulated arm.
struct TeachKeys {
  bool joints = false;  ///< joint mode: the arrow keys jog joint `joint`, and `r NAME` records joint angles
  int joint = 0;        ///< the joint the arrow keys jog in joint mode (0..5; keys `1` ... `6` choose it)
};

/// The action of one key of the interactive session (arrow keys as their escape sequences: "\x1b[A", ...;
/// page keys "\x1b[5~", "\x1b[6~"); `<` and `>` turn the tool, `+` and `-` double and halve the step.
/// `j` toggles joint mode in `keys` (a MODE action saying which); there `1` ... `6` choose the joint and
/// right/up jog it forward, left/down back. nullopt for a key with no action; `r` is returned as RECORD
/// with an empty name (the session asks it).
std::optional<TeachAction> teach_key(const std::string& key, double step, TeachKeys& keys);

}  // namespace cellnet::cli
