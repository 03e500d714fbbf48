// SPDX-License-Identifier: Apache-2.0
// `cellnet teach CELL DEVICE [--positions FILE] [--script FILE] [--frame NAME] [--step MM] [--json]`: teach-in
// of positions (paper section 4.2, "reference positions set by a separate teaching method"). The tool is
// jogged through the device's normal command path (a one-statement MOVES to the jogged pose, or a MOVE to the
// jogged joint angles of an articulated arm, sent by the
// cell's `teach` verb outside the net: the arm's reach, joint limits and singularity checks, its alarms
// and the e-stop apply), and `r NAME` writes where the tool is (in joint mode: the joint angles, a precision
// point) into the position file the net's action places use, keeping its comments and its other positions.
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include "cell_client.hpp"
#include "cellnet/base/compiler_style.hpp"
#include "cellnet/robot_language/position_data.hpp"
#include "cellnet/robot_language/position_writer.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "teach_actions.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;
using Op = TeachAction::Op;

/// The terminal in raw mode (no echo, a key at a time) while it lives; restored on the way out.
class RawTerminal {
 public:
  RawTerminal() {
    saved_ok_ = ::tcgetattr(STDIN_FILENO, &saved_) == 0;
    raw();
  }
  ~RawTerminal() { cooked(); }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  /// Back to lines (to read a position's name), until raw() again.
  void cooked() {
    if (saved_ok_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  void raw() {
    if (!saved_ok_) return;
    termios r = saved_;
    r.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    r.c_cc[VMIN] = 1;
    r.c_cc[VTIME] = 0;
    ::tcsetattr(STDIN_FILENO, TCSANOW, &r);
  }

 private:
  termios saved_{};
  bool saved_ok_ = false;
};

/// Reads one key (an escape sequence whole); "" at the end of input.
std::string read_key() {
  char c = 0;
  if (::read(STDIN_FILENO, &c, 1) != 1) return {};
  std::string key(1, c);
  if (c != '\x1b') return key;
  // CSI: ESC [ then parameters up to a final byte in @..~.
  for (int i = 0; i < 6; ++i) {
    if (::read(STDIN_FILENO, &c, 1) != 1) break;
    key += c;
    if (key.size() > 2 && c >= '@' && c <= '~') break;
  }
  return key;
}

class TeachCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "teach",
        "Teach-in of positions on a running cell started with `allow_teach: true`: jog DEVICE's tool (arrow keys "
        "x/y, page keys z, < > yaw, + - the step; j toggles joint mode, where 1-6 choose a joint of an "
        "articulated arm and the arrow keys turn it), o/c open/close the gripper, r NAME records where the tool is "
        "(in joint mode the joint angles, `NAME joints j1 ... j6`) into the position file (its comments and other "
        "positions kept), q quits. Jogs go through the device's "
        "normal command path, so its limits, alarms and the e-stop apply");
    sub->add_option("CELL", cell_, "the running cell")->required();
    sub->add_option("DEVICE", device_, "the arm to jog")->required();
    sub->add_option("--positions", positions_,
                    "the position file to write (created when missing); by default the one the net's action places "
                    "of DEVICE use");
    sub->add_option("--script", script_,
                    "the same actions as text, one a line: x+ x- y+ y- z+ z- yaw+ yaw-, j1+ ... j6- (one joint by "
                    "the step in degrees), joints, tool (joint or tool mode: what r records), step MM, open, close, r NAME, "
                    "where, q (# starts a comment)");
    sub->add_option("--frame", frame_,
                    "jog along the axes of this frame of the position file, and record positions `in` it");
    sub->add_option("--step", step_, "jog step in mm (and degrees for yaw)")->check(CLI::Range(0.1, 1000.0));
    sub->add_flag("--json", json_, R"(one JSON object a line per action: {"action", "ok", "pose", "message"})");
    return sub;
  }

  int run() override {
    json status;
    if (const int rc = ask_cell(cell_, "teach_status", {{"device", device_}}, status); rc != OK) return rc;
    if (const int rc = choose_positions(status); rc != OK) return rc;
    if (const int rc = load_frame(); rc != OK) return rc;
    if (status["pose"].is_null()) {
      std::cerr << "cellnet teach: device '" << device_ << "' reports no tool pose (the `pose` sample of an arm)\n";
      return REFUSED;
    }
    remember(status);
    jog_file_ = std::filesystem::temp_directory_path() / ("cellnet-teach-" + std::to_string(::getpid()) + ".pos");
    const int rc = script_.empty() ? interactive() : scripted();
    std::error_code ignored;
    std::filesystem::remove(jog_file_, ignored);
    return rc;
  }

 private:
  /// Without --positions, the one position file the net's action places of the device use.
  int choose_positions(const json& status) {
    if (!positions_.empty()) return OK;
    const auto files = status.value("position_files", std::vector<std::string>{});
    if (files.size() == 1) {
      positions_ = files.front();
      return OK;
    }
    std::cerr << "cellnet teach: " << (files.empty() ? "no action place of device '" + device_ + "' names a position file"
                                                     : "the action places of device '" + device_ + "' use " +
                                                           std::to_string(files.size()) + " position files")
              << "; say which to write with --positions FILE\n";
    for (const auto& file : files) std::cerr << "  " << file << "\n";
    return REFUSED;
  }

  /// The frame's pose in the base frame (identity for none).
  int load_frame() {
    if (frame_.empty()) return OK;
    const auto loaded = robot::load_positions(positions_);
    std::string error;
    const auto frame = loaded.ok() ? loaded.table.resolve(frame_, error) : std::nullopt;
    if (!frame) {
      std::cerr << "cellnet teach: " << positions_ << ": no frame '" << frame_ << "' to jog in"
                << (error.empty() ? "" : " (" + error + ")") << "\n";
      return REFUSED;
    }
    frame_pose_ = *frame;
    return OK;
  }

  /// Reads the whole script first, so a mistake on its last line moves nothing.
  int scripted() {
    std::ifstream in(script_);
    if (!in) {
      std::cerr << "cellnet teach: cannot read script '" << script_ << "'\n";
      return REFUSED;
    }
    std::vector<TeachAction> actions;
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      std::string error;
      const auto action = parse_teach_line(line, error);
      if (!action && !error.empty()) {
        std::cerr << base::format_compiler_style({{script_, line_no, 1}, error}) << "\n";
        return REFUSED;
      }
      if (action) actions.push_back(*action);
    }
    int worst = OK;
    for (const auto& action : actions) {
      if (action.op == Op::QUIT) break;
      // The cell's refusal (no teach-in allowed, e-stop, the device busy) ends the session; a jog the device
      // failed does not.
      const int rc = perform(action);
      if (rc == NO_CELL || rc == REFUSED) return rc;
      if (rc != OK) worst = rc;
    }
    return worst;
  }

  int interactive() {
    if (::isatty(STDIN_FILENO) == 0) {
      std::cerr << "cellnet teach: the interactive session needs a terminal; give --script FILE\n";
      return USAGE;
    }
    std::cout << "teach " << device_ << " of " << cell_ << ": arrows x/y, page up/down z, < > yaw, + - step ("
              << step_ << "), j joint mode (1-6 a joint, arrows turn it), o open, c close, r record, w where, q quit\n";
    RawTerminal terminal;
    for (;;) {
      const std::string key = read_key();
      if (key.empty()) break;
      auto action = teach_key(key, step_, keys_);
      if (!action) continue;
      if (action->op == Op::QUIT) break;
      if (action->op == Op::RECORD) {
        terminal.cooked();
        std::cout << "record as: " << std::flush;
        std::string name;
        std::getline(std::cin, name);
        terminal.raw();
        std::string error;
        action = parse_teach_line("r " + name, error);
        if (!action) {
          std::cout << error << "\n";
          continue;
        }
      }
      if (const int rc = perform(*action); rc == NO_CELL) return rc;
    }
    return OK;
  }

  /// Carries out one action; prints what became of it.
  int perform(const TeachAction& action) {
    switch (action.op) {
      case Op::STEP:
        step_ = action.value;
        return say(action, true, "step " + number(step_));
      case Op::OPEN:
      case Op::CLOSE:
        return command(action, action.op == Op::OPEN ? "OPEN" : "CLOSE", {});
      case Op::JOG:
        return jog(action);
      case Op::JOINT_JOG:
        return joint_jog(action);
      case Op::MODE:
        keys_.joints = action.joint_mode;
        return say(action, true, "");
      case Op::RECORD:
        return record(action);
      case Op::WHERE:
      case Op::QUIT: {
        json status;
        if (const int rc = ask_cell(cell_, "teach_status", {{"device", device_}}, status); rc != OK) return rc;
        remember(status);
        return say(action, true, "");
      }
    }
    return OK;
  }

  int jog(const TeachAction& action) {
    // The step along the chosen frame's axis (yaw about its z), as a pose in the base frame.
    const Eigen::Isometry3d at = robot::pose(pose_[0], pose_[1], pose_[2], 0, 0, pose_[3]);
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    double turn = 0;
    if (action.axis < 3) {
      offset[action.axis] = action.sign * step_;
    } else {
      turn = action.sign * step_;
    }
    const Eigen::Vector3d position = at.translation() + frame_pose_.linear() * offset;
    const double yaw = pose_[3] + turn;
    std::ostringstream line;
    line << "jog " << position.x() << " " << position.y() << " " << position.z() << " 0 0 " << yaw;
    return write_jog(line.str()) ? command(action, "MOVES", {{"target", "jog"}}) : REFUSED;
  }

  /// One joint by the step (degrees): a one-statement MOVE to the jogged joint angles (a precision point), so
  /// the joints' travel and the arm's configuration are checked by the device like any program's.
  int joint_jog(const TeachAction& action) {
    if (joints_.size() != static_cast<std::size_t>(teach_joint_count)) return no_joints(action);
    std::vector<double> q = joints_;
    q[static_cast<std::size_t>(action.axis)] += action.sign * step_;
    std::ostringstream line;
    line.precision(10);
    line << "jog joints";
    for (const double angle : q) line << " " << angle;
    // The arm's task axes keep the tool vertical: the wrist turns along so that it stays pointing down.
    return write_jog(line.str()) ? command(action, "MOVE", {{"target", "jog"}, {"wrist", "down"}}) : REFUSED;
  }

  /// The position file of the jog under way: one position `jog` on `line`.
  bool write_jog(const std::string& line) const {
    std::ofstream out(jog_file_);
    out << "# written by cellnet teach: the pose of the jog under way\n" << line << "\n";
    out.close();
    if (!out) std::cerr << "cellnet teach: cannot write " << jog_file_.string() << "\n";
    return static_cast<bool>(out);
  }

  /// Takes the tool's pose and (an articulated arm) the joint angles from a teach_status answer.
  void remember(const json& status) {
    if (status["pose"].is_array()) pose_ = status["pose"].get<std::vector<double>>();
    if (status["joints"].is_array()) joints_ = status["joints"].get<std::vector<double>>();
  }

  /// Sends one command outside the net and waits (bounded) for its end.
  int command(const TeachAction& action, const std::string& name, const json& params) {
    json sent;
    json args{{"device", device_}, {"command", name}, {"params", params}};
    if (params.contains("target")) args["positions"] = jog_file_.string();
    if (const int rc = ask_cell(cell_, "teach", args, sent); rc != OK) {
      if (rc == REFUSED) say(action, false, sent.value("message", "refused"));
      return rc;
    }
    const auto seq = sent["seq"].get<std::uint64_t>();
    json status;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      if (const int rc = ask_cell(cell_, "teach_status", {{"device", device_}, {"seq", seq}}, status); rc != OK)
        return rc;
      if (status["ended"].get<bool>()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!status.value("ended", false)) return say(action, false, "no end of " + name + " within 120 s");
    // The pose after the command: the arm samples where it stopped just ahead of its end status, and the
    // supervisor takes both in that order, so the answer that says it ended already carries that pose.
    remember(status);
    const bool done = status["done"].get<bool>();
    say(action, done, done ? "" : status.value("message", ""));
    return done ? OK : RUNTIME_FAULT;
  }

  /// Records where the arm is: in joint mode its joint angles (a precision point, which no frame changes),
  /// else the tool's pose in the chosen frame.
  int record(const TeachAction& action) {
    json status;
    if (const int rc = ask_cell(cell_, "teach_status", {{"device", device_}}, status); rc != OK) return rc;
    remember(status);
    if (keys_.joints && joints_.size() != static_cast<std::size_t>(teach_joint_count)) return no_joints(action);
    const Eigen::Isometry3d at = robot::pose(pose_[0], pose_[1], pose_[2], 0, 0, pose_[3]);
    const std::string error = keys_.joints
                                  ? robot::record_joints(positions_, action.name, joints_)
                                  : robot::record_position(positions_, action.name, frame_pose_.inverse() * at, frame_);
    if (!error.empty()) {
      say(action, false, error);
      return REFUSED;
    }
    const std::string in = keys_.joints ? " in joints" : frame_.empty() ? "" : " in " + frame_;
    return say(action, true, "taught " + action.name + in + " -> " + positions_);
  }

  int no_joints(const TeachAction& action) const {
    return say(action, false, "device '" + device_ + "' reports no joint angles (the `joints` sample of an "
                              "articulated arm): jog it along x y z yaw");
  }

  int say(const TeachAction& action, bool ok, const std::string& message) const {
    if (json_) {
      json line{{"action", action.text}, {"ok", ok}, {"pose", pose_}, {"message", message}};
      if (!joints_.empty()) line["joints"] = joints_;
      std::cout << line.dump() << "\n";
    } else {
      std::cout << action.text << ": " << (ok ? "" : "FAILED: ") << message << (message.empty() ? "" : "; ")
                << "tool at (" << number(pose_[0]) << ", " << number(pose_[1]) << ", " << number(pose_[2])
                << ") yaw " << number(pose_[3]);
      if (!joints_.empty()) {
        std::cout << ", joints";
        for (const double angle : joints_) std::cout << " " << number(angle);
      }
      std::cout << "\n";
    }
    std::cout.flush();
    return ok ? OK : RUNTIME_FAULT;
  }

  static std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", v);
    return text;
  }

  std::string cell_;
  std::string device_;
  std::string positions_;
  std::string script_;
  std::string frame_;
  double step_ = 10;
  bool json_ = false;
  Eigen::Isometry3d frame_pose_ = Eigen::Isometry3d::Identity();
  std::vector<double> pose_;
  std::vector<double> joints_;  // an articulated arm's joint angles (degrees), empty for a Cartesian arm
  TeachKeys keys_;
  std::filesystem::path jog_file_;
};

}  // namespace

std::unique_ptr<Command> make_teach_command() { return std::make_unique<TeachCommand>(); }

}  // namespace cellnet::cli
