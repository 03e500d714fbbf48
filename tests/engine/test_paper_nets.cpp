// SPDX-License-Identifier: Apache-2.0
// The nets of the design paper (nets/fig*.yaml) and the carrying task (nets/carrying.yaml), each loaded,
// simulated and checked against the behaviour the paper describes for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/engine/sim_script.hpp"
#include "cellnet/engine/simulator.hpp"
#include "test_paths.hpp"

namespace cellnet::engine {
namespace {

using test::source_path;

/// Loads (expanding macros) and compiles a net of the source tree; nullptr, with a test failure, if invalid.
std::shared_ptr<const net::CompiledNet> load_compiled(const std::string& relative) {
  net::LoadResult result = net::load_net(source_path(relative));
  if (!result.ok()) {
    ADD_FAILURE() << relative << " does not load:\n" << result.diagnostics.to_string();
    return nullptr;
  }
  return compile(*result.net);
}

/// The same net compiled under `pt` semantics: capacities dropped, so a contact would overfill a place.
std::shared_ptr<const net::CompiledNet> load_compiled_pt(const std::string& relative) {
  net::LoadResult result = net::load_net(source_path(relative));
  if (!result.ok()) {
    ADD_FAILURE() << relative << " does not load:\n" << result.diagnostics.to_string();
    return nullptr;
  }
  return compile(*result.net, net::Semantics::PT);
}

/// True when some transition has no input place (a source transition: only the `ce` rule bounds it).
bool has_source_transition(const net::CompiledNet& net) {
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    if (net.inputs[t].empty() && net.reads[t].empty()) return true;
  }
  return false;
}

/// A signals script written inline, checked against the net it is for.
SimScript script_text(const std::string& text, const net::CompiledNet& net) {
  SimScriptResult parsed = parse_sim_script(text, "inline.signals");
  parsed.diagnostics.append(check_sim_script(parsed.script, net));
  EXPECT_TRUE(parsed.diagnostics.ok()) << parsed.diagnostics.to_string();
  return parsed.script;
}

/// A signals script of the source tree, checked against the net it is for.
SimScript script_file(const std::string& relative, const net::CompiledNet& net) {
  SimScriptResult parsed = read_sim_script(source_path(relative));
  parsed.diagnostics.append(check_sim_script(parsed.script, net));
  EXPECT_TRUE(parsed.diagnostics.ok()) << parsed.diagnostics.to_string();
  return parsed.script;
}

/// A command as the device sees it.
struct SentCommand {
  std::string place;
  std::string name;  ///< device.command
  std::string code;  ///< params["code"], when given
  double time;
  bool operator==(const SentCommand& o) const { return name == o.name && time == o.time; }
};

/// One simulation run of a net with everything it did recorded.
class Play final : public SimObserver {
  // First, so that they are made before the public members that read them.
  std::shared_ptr<const net::CompiledNet> net_;
  Simulator sim_;

 public:
  Play(std::shared_ptr<const net::CompiledNet> net, SimScript script, SimOptions options = {})
      : net_(std::move(net)), sim_(net_, std::move(script), options), bounds(net_->capacity) {
    sim_.add_observer(this);
  }

  /// Called after every firing with the new marking (the invariant checks of the tests).
  std::function<void(const Play&)> each_firing;
  /// Tokens a place may hold; a firing that puts more is recorded in `unsafe`. The net's capacities by
  /// default; a `pt` run is given the capacities of the `ce` net to find contacts.
  std::vector<std::uint32_t> bounds;

  SimSummary run() { return summary = sim_.run(); }

  void on_fire(const FiringEvent& e) override {
    fired.push_back(net_->transition_ids[e.transition]);
    fire_times.push_back(e.time);
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) {
      if (bounds[p] != net::UNBOUNDED && tokens(p) > bounds[p]) unsafe.push_back(net_->place_ids[p] + " after " + fired.back());
    }
    if (each_firing) each_firing(*this);
  }
  void on_command(const CommandEvent& e) override {
    const net::ActionBinding& a = net_->actions[e.action];
    auto code = a.params.find("code");
    commands.push_back(SentCommand{net_->place_ids[e.place], a.device + "." + a.command,
                                   code == a.params.end() ? "" : code->second, e.time});
  }
  void on_alarm(const AlarmEvent& e) override {
    alarms.push_back(net_->signals[e.signal].name);
    alarm_times.push_back(e.time);
  }
  void on_status(net::PlaceId place, CommandStatus status, double time) override {
    statuses.push_back(net_->place_ids[place] + (status == CommandStatus::DONE ? " done" : " failed"));
    status_times[net_->place_ids[place]].push_back(time);
  }

  [[nodiscard]] const net::CompiledNet& net() const { return *net_; }
  [[nodiscard]] const Engine& engine() const { return sim_.engine(); }
  [[nodiscard]] std::uint32_t tokens(net::PlaceId p) const { return sim_.engine().marking()[p]; }
  [[nodiscard]] std::uint32_t tokens(const std::string& place) const {
    const std::int64_t p = net_->find_place(place);
    EXPECT_GE(p, 0) << "no place " << place;
    return p < 0 ? 0 : tokens(static_cast<net::PlaceId>(p));
  }
  /// Tokens in every place whose id starts with `prefix`.
  [[nodiscard]] std::uint32_t tokens_under(const std::string& prefix) const {
    std::uint32_t sum = 0;
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) {
      if (net_->place_ids[p].rfind(prefix, 0) == 0) sum += tokens(p);
    }
    return sum;
  }
  [[nodiscard]] std::size_t times_fired(const std::string& transition) const {
    return static_cast<std::size_t>(std::count(fired.begin(), fired.end(), transition));
  }
  [[nodiscard]] std::vector<double> firing_times(const std::string& transition) const {
    std::vector<double> out;
    for (std::size_t i = 0; i < fired.size(); ++i) {
      if (fired[i] == transition) out.push_back(fire_times[i]);
    }
    return out;
  }
  /// Commands named `device.command` (or every command when empty), in the order sent.
  [[nodiscard]] std::vector<SentCommand> sent(const std::string& name = "") const {
    std::vector<SentCommand> out;
    for (const auto& c : commands) {
      if (name.empty() || c.name == name) out.push_back(c);
    }
    return out;
  }
  /// Commands to one device, as device.command strings in order.
  [[nodiscard]] std::vector<std::string> sent_to(const std::string& device) const {
    std::vector<std::string> out;
    for (const auto& c : commands) {
      if (c.name.rfind(device + ".", 0) == 0) out.push_back(c.name);
    }
    return out;
  }
  /// The places holding tokens, as `id` or `id*N`.
  [[nodiscard]] std::set<std::string> marked() const {
    std::set<std::string> out;
    for (net::PlaceId p = 0; p < net_->place_count(); ++p) {
      if (tokens(p) == 1) out.insert(net_->place_ids[p]);
      if (tokens(p) > 1) out.insert(net_->place_ids[p] + "*" + std::to_string(tokens(p)));
    }
    return out;
  }
  /// The clauses that keep `transition` from firing.
  [[nodiscard]] std::vector<Blocker> why(const std::string& transition) const {
    const std::int64_t t = net_->find_transition(transition);
    EXPECT_GE(t, 0) << "no transition " << transition;
    return t < 0 ? std::vector<Blocker>{} : sim_.engine().why(static_cast<net::TransitionId>(t));
  }
  [[nodiscard]] bool any_enabled() const {
    for (net::TransitionId t = 0; t < net_->transition_count(); ++t) {
      if (sim_.engine().enabled(t)) return true;
    }
    return false;
  }

  SimSummary summary;
  std::vector<std::string> fired;
  std::vector<double> fire_times;
  std::vector<SentCommand> commands;
  std::vector<std::string> alarms;
  std::vector<double> alarm_times;
  std::vector<std::string> statuses;
  std::map<std::string, std::vector<double>> status_times;
  std::vector<std::string> unsafe;  ///< places found above their capacity, with the firing that did it

};

/// True when some clause of `why` is of `kind` and names `what` (a place or signal, quoted in the text).
bool blocked_by(const std::vector<Blocker>& why, Blocker::Kind kind, const std::string& what) {
  return std::any_of(why.begin(), why.end(), [&](const Blocker& b) {
    return b.kind == kind && b.text.find("'" + what + "'") != std::string::npos;
  });
}

/// Transitions whose input or output places belong to another controller than the transition.
std::vector<std::string> arcs_across_controllers(const net::CompiledNet& net) {
  std::vector<std::string> out;
  for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
    std::set<std::string> owners;
    for (const auto* arcs : {&net.inputs[t], &net.outputs[t], &net.reads[t]}) {
      for (const auto& a : *arcs) owners.insert(net.place_controller[a.place]);
    }
    if (owners.size() > 1 || (owners.size() == 1 && *owners.begin() != net.transition_controller[t])) {
      out.push_back(net.transition_ids[t]);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Every file

TEST(PaperNets, AllNetsInNetsDirectoryAreValid) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(source_path("nets"))) {
    if (!entry.is_regular_file() || entry.path().extension() != ".yaml") continue;
    if (entry.path().stem().extension() == ".flow") continue;  // a work flow (`cellnet workflow`), not a net
    ++count;
    net::LoadResult result = net::load_net(entry.path().string());
    EXPECT_TRUE(result.ok()) << entry.path() << ":\n" << result.diagnostics.to_string();
    if (!result.ok()) continue;
    auto compiled = compile(*result.net);
    EXPECT_GT(compiled->place_count(), 0U) << entry.path();
    EXPECT_GT(compiled->transition_count(), 0U) << entry.path();
    for (const auto& p : result.net->places) {
      EXPECT_TRUE(p.subnet.empty()) << entry.path() << ": " << p.id;
      if (!p.action) continue;
      // The sequence program and position data an action names exist (paths are relative to the net file).
      for (const std::string* file : {&p.action->program, &p.action->positions}) {
        if (!file->empty()) {
          EXPECT_TRUE(std::filesystem::exists(*file)) << entry.path() << ": " << p.id << ": " << *file;
        }
      }
    }
  }
  // 18 nets of the paper, the carrying task and 4 subnets; a missing file shows up here.
  EXPECT_GE(count, 23U);
}

TEST(PaperNets, EverySignalsScriptFitsTheNetsItIsFor) {
  const std::map<std::string, std::vector<std::string>> scripts = {
      {"carrying.signals", {"carrying.yaml"}},
      {"fig02a_robotic_action_macro.signals", {"fig02a_robotic_action_macro.yaml"}},
      {"fig02b_robotic_action.signals", {"fig02b_robotic_action.yaml"}},
      {"fig03_chucking.signals", {"fig03_chucking.yaml"}},
      {"fig04_pick_and_place.signals",
       {"fig04a_pick_and_place.yaml", "fig04b_pick_and_place_robot.yaml", "fig04c_pick_and_place_macro.yaml"}},
      {"fig05_two_motion_units.signals", {"fig05_two_motion_units.yaml"}},
      {"fig06_task_selection.signals", {"fig06_task_selection.yaml"}},
      {"fig07_task_selection_val.signals", {"fig07_task_selection_val.yaml"}},
      {"fig08_cooperation.signals", {"fig08a_cooperation_cyclic.yaml", "fig08b_cooperation_parallel.yaml"}},
      {"fig09_loop.signals", {"fig09a_loop_without_token.yaml", "fig09b_loop_parallel.yaml"}},
      {"fig10_gate_synchronization.signals", {"fig10_gate_synchronization.yaml"}},
      {"fig11_decomposition.signals", {"fig11a_shared_transition.yaml", "fig11b_decomposed.yaml"}},
      {"fig18_mutex.signals", {"fig18_mutex.yaml"}},
      {"fig19_alarm.signals", {"fig19_alarm_signalling.yaml"}},
      {"fig19_end.signals", {"fig19_alarm_signalling.yaml"}},
      {"sensing_pick.signals", {"sensing_pick.yaml"}},
  };
  for (const auto& entry : std::filesystem::directory_iterator(source_path("nets"))) {
    if (entry.path().extension() != ".signals") continue;
    EXPECT_TRUE(scripts.count(entry.path().filename().string()))
        << entry.path() << " is not checked by this test: add it to the table";
  }
  for (const auto& [script, nets] : scripts) {
    for (const auto& net : nets) {
      SCOPED_TRACE(script + " on " + net);
      auto compiled = load_compiled("nets/" + net);
      ASSERT_NE(compiled, nullptr);
      Play sut(compiled, script_file("nets/" + script, *compiled));
      const SimSummary summary = sut.run();
      EXPECT_EQ(summary.stop_reason, "quiescent");
      EXPECT_GT(summary.firings, 0U);
      if (has_source_transition(*compiled)) continue;
      // Without a source transition the net is safe by its structure, not only by the `ce` rule: under
      // `pt` semantics the same script fires the same way and no place ever holds more than its capacity.
      auto as_pt = load_compiled_pt("nets/" + net);
      Play pt(as_pt, script_file("nets/" + script, *as_pt));
      pt.bounds = compiled->capacity;
      pt.run();
      EXPECT_TRUE(pt.unsafe.empty()) << "contact: " << pt.unsafe.front();
      EXPECT_EQ(pt.fired, sut.fired);
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Fig. 2: robotic action

TEST(Fig02RoboticAction, CommandGoesOutAtStartAndEndWaitsForItsStatus) {
  auto net = load_compiled("nets/fig02b_robotic_action.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig02b_robotic_action.signals", *net));
  sut.run();
  EXPECT_EQ(sut.fired, (std::vector<std::string>{"start", "end", "begin_wait", "interval_elapsed", "part_sensed"}));
  ASSERT_EQ(sut.commands.size(), 2U);
  EXPECT_EQ(sut.commands[0].name, "arm.MOVE");
  EXPECT_EQ(sut.commands[0].time, 0.0);  // sent when Start fired
  EXPECT_EQ(sut.firing_times("end"), std::vector<double>{2.0});  // when the arm reported its end
  EXPECT_EQ(sut.commands[1].name, "timer.wait");
  const auto waiting = static_cast<net::PlaceId>(net->find_place("waiting_time"));
  EXPECT_EQ(net->actions[static_cast<std::size_t>(net->place_action[waiting])].params.at("interval"), "1.5");
  EXPECT_EQ(sut.firing_times("interval_elapsed"), std::vector<double>{3.5});  // the timer's 1.5 s
  EXPECT_EQ(sut.firing_times("part_sensed"), std::vector<double>{6.0});       // the sensing module's gate
  EXPECT_EQ(sut.marked(), std::set<std::string>{"finished"});
}

TEST(Fig02RoboticAction, ActionStaysInProgressWhileTheRobotHasNotEnded) {
  auto net = load_compiled("nets/fig02b_robotic_action.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_text("at 0 set start\nnever arm\n", *net));
  sut.run();
  EXPECT_EQ(sut.fired, std::vector<std::string>{"start"});
  EXPECT_EQ(sut.marked(), std::set<std::string>{"action"});
  const auto why = sut.why("end");
  ASSERT_EQ(why.size(), 1U);
  EXPECT_EQ(why[0].kind, Blocker::Kind::WAITING_COMMAND);
  EXPECT_NE(why[0].text.find("waiting for the command of 'action' to end"), std::string::npos) << why[0].text;
}

TEST(Fig02RoboticAction, MacroPlaceExpandsToStartActionEndCompleted) {
  auto net = load_compiled("nets/fig02a_robotic_action_macro.yaml");
  ASSERT_NE(net, nullptr);
  EXPECT_LT(net->find_place("move_home"), 0);
  for (const char* p : {"move_home/requested", "move_home/action", "move_home/completed"}) {
    EXPECT_GE(net->find_place(p), 0) << p;
  }
  Play sut(net, script_file("nets/fig02a_robotic_action_macro.signals", *net));
  sut.run();
  EXPECT_EQ(sut.fired, (std::vector<std::string>{"request", "move_home/start", "move_home/end", "release"}));
  ASSERT_EQ(sut.commands.size(), 1U);
  EXPECT_EQ(sut.commands[0].name, "arm.MOVE");
  EXPECT_EQ(sut.commands[0].place, "move_home/action");
  EXPECT_EQ(sut.firing_times("release"), std::vector<double>{2.0});
  EXPECT_EQ(sut.marked(), std::set<std::string>{"finished"});
}

// ---------------------------------------------------------------------------------------------------
// Fig. 3: chucking with an external device

TEST(Fig03Chucking, LoadingPathHoldsOneTokenAndCommandsGoC1ToC6) {
  auto net = load_compiled("nets/fig03_chucking.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig03_chucking.signals", *net));
  std::uint32_t most_on_path = 0;
  sut.each_firing = [&](const Play& p) { most_on_path = std::max(most_on_path, p.tokens_under("loading/")); };
  sut.run();
  EXPECT_EQ(most_on_path, 1U);
  std::vector<std::string> codes;
  for (const auto& c : sut.commands) codes.push_back(c.code);
  const std::vector<std::string> cycle = {"C1", "C2", "C3", "C4", "C5", "C6"};
  std::vector<std::string> two_parts = cycle;
  two_parts.insert(two_parts.end(), cycle.begin(), cycle.end());
  EXPECT_EQ(codes, two_parts);
  // C3 (chuck) and C6 (machining) go to the external device, the rest to the robot.
  EXPECT_EQ(sut.sent_to("lathe"), (std::vector<std::string>{"lathe.CHUCK", "lathe.RUN", "lathe.CHUCK", "lathe.RUN"}));
  EXPECT_EQ(net->place_controller[static_cast<net::PlaceId>(net->find_place("loading/chuck"))], "machine");
  EXPECT_EQ(sut.marked(), (std::set<std::string>{"robot_idle", "machine_idle"}));
}

// ---------------------------------------------------------------------------------------------------
// Fig. 4: pick-and-place

const char* const PICK_PATH[] = {"approach", "grasp", "carry", "release"};

std::uint32_t parts_on_path(const Play& p, const std::string& prefix) {
  std::uint32_t n = 0;
  for (const char* place : PICK_PATH) n += p.tokens(prefix + place);
  return n;
}

TEST(Fig04PickAndPlace, FirstTransitionNeverFiresAgainUntilTheLastHasFired) {
  // The text's property of Fig. 4(a) itself (tests/analysis/test_paper_net_properties.cpp proves it for every
  // reachable marking); here the parts come as fast as the feeder can deliver them.
  auto net = load_compiled("nets/fig04a_pick_and_place.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig04_pick_and_place.signals", *net));
  std::uint32_t most = 0;
  sut.each_firing = [&](const Play& p) { most = std::max(most, parts_on_path(p, "")); };
  sut.run();
  EXPECT_EQ(most, 1U);
  EXPECT_EQ(sut.times_fired("take_away"), 3U);
  const auto picks = sut.firing_times("pick");
  const auto places = sut.firing_times("place");
  ASSERT_EQ(picks.size(), 3U);
  ASSERT_EQ(places.size(), 3U);
  for (std::size_t i = 1; i < picks.size(); ++i) EXPECT_GE(picks[i], places[i - 1]);
}

TEST(Fig04PickAndPlace, RobotPlaceBoundsTheRobotToOnePartAtATime) {
  auto net = load_compiled("nets/fig04b_pick_and_place_robot.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig04_pick_and_place.signals", *net));
  std::uint32_t most = 0;
  bool robot_tracks_path = true;
  sut.each_firing = [&](const Play& p) {
    most = std::max(most, parts_on_path(p, ""));
    robot_tracks_path = robot_tracks_path && p.tokens("robot") == parts_on_path(p, "");
  };
  sut.run();
  EXPECT_EQ(most, 1U);
  EXPECT_TRUE(robot_tracks_path) << "a token in Robot means exactly: the robot is operating on a part";
  EXPECT_EQ(sut.times_fired("take_away"), 3U);
  // `pick` fires again only after `place`.
  const auto picks = sut.firing_times("pick");
  const auto places = sut.firing_times("place");
  ASSERT_EQ(picks.size(), 3U);
  ASSERT_EQ(places.size(), 3U);
  for (std::size_t i = 1; i < picks.size(); ++i) EXPECT_GE(picks[i], places[i - 1]);
}

TEST(Fig04PickAndPlace, MacroFormExpandsToTheNetWithTheRobotPlace) {
  auto macro = load_compiled("nets/fig04c_pick_and_place_macro.yaml");
  auto detailed = load_compiled("nets/fig04b_pick_and_place_robot.yaml");
  ASSERT_NE(macro, nullptr);
  ASSERT_NE(detailed, nullptr);
  EXPECT_EQ(macro->place_count(), detailed->place_count());
  EXPECT_EQ(macro->transition_count(), detailed->transition_count());
  Play sut(macro, script_file("nets/fig04_pick_and_place.signals", *macro));
  Play reference(detailed, script_file("nets/fig04_pick_and_place.signals", *detailed));
  std::uint32_t most = 0;
  sut.each_firing = [&](const Play& p) { most = std::max(most, parts_on_path(p, "robot/")); };
  sut.run();
  reference.run();
  EXPECT_EQ(most, 1U);
  EXPECT_EQ(sut.commands, reference.commands);  // same device.command at the same times
  EXPECT_EQ(sut.times_fired("take_away"), 3U);
}

// ---------------------------------------------------------------------------------------------------
// Fig. 5: two motion units

TEST(Fig05TwoMotionUnits, EachUnitWorksOnOnePartAtATimeWhileBothWorkAtOnce) {
  auto net = load_compiled("nets/fig05_two_motion_units.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig05_two_motion_units.signals", *net));
  std::uint32_t most1 = 0, most2 = 0;
  bool both_busy = false;
  sut.each_firing = [&](const Play& p) {
    const std::uint32_t unit1 = p.tokens("unit1_reach") + p.tokens("unit1_transfer");
    const std::uint32_t unit2 = p.tokens("unit2_insert") + p.tokens("unit2_fasten");
    most1 = std::max(most1, unit1);
    most2 = std::max(most2, unit2);
    both_busy = both_busy || (unit1 == 1 && unit2 == 1);
  };
  sut.run();
  EXPECT_EQ(most1, 1U);
  EXPECT_EQ(most2, 1U);
  EXPECT_TRUE(both_busy) << "unit 1 takes the next part while unit 2 works on the last";
  EXPECT_EQ(sut.sent_to("unit1"), (std::vector<std::string>{"unit1.REACH", "unit1.TRANSFER", "unit1.REACH",
                                                             "unit1.TRANSFER", "unit1.REACH", "unit1.TRANSFER"}));
  EXPECT_EQ(sut.times_fired("assembled"), 3U);
  // Unit 1 ends its first part at 2 s, unit 2 its first at 5 s, its last at 2 + 3 * 3 = 11 s.
  EXPECT_EQ(sut.firing_times("assembled"), (std::vector<double>{5.0, 8.0, 11.0}));
  EXPECT_EQ(sut.marked(), (std::set<std::string>{"unit1_free", "unit2_free"}));
}

// ---------------------------------------------------------------------------------------------------
// Fig. 6 and 7: task selection

TEST(Fig06TaskSelection, ConflictWaitsForTheUpperLevelChoice) {
  auto net = load_compiled("nets/fig06_task_selection.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, SimScript{});
  const SimSummary summary = sut.run();
  EXPECT_EQ(summary.firings, 0U);
  const auto pending = sut.engine().pending_choices();
  ASSERT_EQ(pending.size(), 2U);
  const auto why = sut.why("select_drilling");
  ASSERT_EQ(why.size(), 1U);
  EXPECT_EQ(why[0].kind, Blocker::Kind::CHOICE_PENDING);
}

TEST(Fig06TaskSelection, UpperLevelChoiceSelectsEachTask) {
  auto net = load_compiled("nets/fig06_task_selection.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig06_task_selection.signals", *net));
  sut.run();
  EXPECT_EQ(sut.sent_to("arm"), (std::vector<std::string>{"arm.DRILL", "arm.DEBURR", "arm.DRILL"}));
  EXPECT_EQ(sut.firing_times("select_deburring"), std::vector<double>{5.0});
  EXPECT_EQ(sut.marked(), std::set<std::string>{"selecting"});
}

TEST(Fig07TaskSelection, InspectionGateSendsTheBadPartToTheRejectBin) {
  auto net = load_compiled("nets/fig07_task_selection_val.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig07_task_selection_val.signals", *net));
  sut.run();
  std::vector<std::string> bins;
  for (const auto& c : sut.sent("arm.PLACE")) bins.push_back(c.place);
  EXPECT_EQ(bins, (std::vector<std::string>{"place_good", "place_reject", "place_good"}));
  EXPECT_EQ(sut.times_fired("part_bad"), 1U);
  EXPECT_EQ(sut.marked(), std::set<std::string>{"idle"});
}

// ---------------------------------------------------------------------------------------------------
// Fig. 8: cooperation of two robots

TEST(Fig08Cooperation, CyclicAndParallelFormsGiveEachRobotTheSameCommands) {
  auto cyclic = load_compiled("nets/fig08a_cooperation_cyclic.yaml");
  auto parallel = load_compiled("nets/fig08b_cooperation_parallel.yaml");
  ASSERT_NE(cyclic, nullptr);
  ASSERT_NE(parallel, nullptr);
  Play a(cyclic, script_file("nets/fig08_cooperation.signals", *cyclic));
  Play b(parallel, script_file("nets/fig08_cooperation.signals", *parallel));
  a.run();
  b.run();
  const std::vector<std::string> arm1 = {"arm1.FETCH", "arm1.HOLD", "arm1.PUT_DOWN"};
  const std::vector<std::string> arm2 = {"arm2.FETCH", "arm2.ATTACH", "arm2.RETRACT"};
  std::vector<std::string> arm1_twice = arm1, arm2_twice = arm2;
  arm1_twice.insert(arm1_twice.end(), arm1.begin(), arm1.end());
  arm2_twice.insert(arm2_twice.end(), arm2.begin(), arm2.end());
  for (Play* sut : {&a, &b}) {
    EXPECT_EQ(sut->sent_to("arm1"), arm1_twice);
    EXPECT_EQ(sut->sent_to("arm2"), arm2_twice);
    EXPECT_EQ(sut->times_fired("join_parts"), 2U);
    EXPECT_EQ(sut->times_fired("release_assembly"), 2U);
  }
  // Both synchronize at the same moments: the slower robot 2 sets the pace in either form.
  EXPECT_EQ(a.firing_times("join_parts"), b.firing_times("join_parts"));
  EXPECT_EQ(a.firing_times("release_assembly"), b.firing_times("release_assembly"));
  // Equivalent forms (tests/analysis/test_paper_net_properties.cpp): every command goes out at the same time.
  EXPECT_EQ(a.commands, b.commands);
  EXPECT_EQ(a.marked(), (std::set<std::string>{"r1_idle", "r2_idle"}));
  EXPECT_EQ(b.marked(), std::set<std::string>{"cell_idle"});
}

TEST(Fig08Cooperation, SharedTransitionWaitsForTheSlowerRobot) {
  auto net = load_compiled("nets/fig08a_cooperation_cyclic.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig08_cooperation.signals", *net));
  sut.run();
  // Robot 1's fetch ends at 1.0, robot 2's at 2.5: holding and attaching start together at 2.5.
  ASSERT_FALSE(sut.sent("arm1.HOLD").empty());
  EXPECT_EQ(sut.sent("arm1.HOLD")[0].time, 2.5);
  EXPECT_EQ(sut.sent("arm2.ATTACH")[0].time, 2.5);
}

// ---------------------------------------------------------------------------------------------------
// Fig. 9: a loop with no token

void expect_fixture_deadlock(const std::string& file) {
  SCOPED_TRACE(file);
  auto net = load_compiled(file);
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig09_loop.signals", *net));
  const SimSummary summary = sut.run();
  EXPECT_EQ(summary.stop_reason, "quiescent");
  EXPECT_FALSE(sut.any_enabled());
  EXPECT_TRUE(sut.engine().running_commands().empty());
  EXPECT_EQ(sut.marked(), (std::set<std::string>{"r1_ready", "r2_ready"}));
  EXPECT_EQ(sut.sent_to("arm1"), std::vector<std::string>{"arm1.FETCH"});  // never PLACE
  EXPECT_EQ(sut.sent_to("arm2"), std::vector<std::string>{"arm2.FETCH"});  // never CLEAR
  // Each stuck transition waits for the empty place of the loop that only the other can fill.
  const auto place_part = sut.why("place_part");
  ASSERT_EQ(place_part.size(), 1U);
  EXPECT_TRUE(blocked_by(place_part, Blocker::Kind::INPUT_EMPTY, "fixture_cleared")) << place_part[0].text;
  const auto clear_fixture = sut.why("clear_fixture");
  ASSERT_EQ(clear_fixture.size(), 1U);
  EXPECT_TRUE(blocked_by(clear_fixture, Blocker::Kind::INPUT_EMPTY, "part_placed")) << clear_fixture[0].text;
}

TEST(Fig09LoopWithoutToken, NetStopsWithBothRobotsStuck) { expect_fixture_deadlock("nets/fig09a_loop_without_token.yaml"); }

TEST(Fig09LoopWithoutToken, ParallelRepresentationStopsTheSameWay) {
  expect_fixture_deadlock("nets/fig09b_loop_parallel.yaml");
}

// ---------------------------------------------------------------------------------------------------
// Fig. 10: synchronization by permissive and inhibitive gates

TEST(Fig10GateSynchronization, EveryPartIsClampedByTheMillBeforeTheLatheLetsGo) {
  auto net = load_compiled("nets/fig10_gate_synchronization.yaml");
  ASSERT_NE(net, nullptr);
  EXPECT_TRUE(arcs_across_controllers(*net).empty()) << "the machines meet through gates only";
  Play sut(net, script_file("nets/fig10_gate_synchronization.signals", *net));
  bool part_always_held = true;
  sut.each_firing = [&](const Play& p) {
    if (p.tokens("lathe_unchucking") == 1 && p.tokens("mill_clamping") == 0) part_always_held = false;
    if (p.tokens("mill_milling") == 1 && (p.tokens("lathe_offering") + p.tokens("lathe_unchucking")) > 0) {
      part_always_held = false;  // milling a part the lathe still holds
    }
  };
  sut.run();
  EXPECT_TRUE(part_always_held);
  const auto clamps = sut.sent("mill.CLAMP");
  const auto unchucks = sut.sent("lathe.UNCHUCK");
  const auto mills = sut.sent("mill.MILL");
  ASSERT_EQ(clamps.size(), 3U);
  ASSERT_EQ(unchucks.size(), 3U);
  ASSERT_EQ(mills.size(), 3U);
  const auto& clamp_done = sut.status_times.at("mill_clamping");
  const auto& unchuck_done = sut.status_times.at("lathe_unchucking");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(unchucks[i].time, clamp_done[i]) << "part " << i;
    EXPECT_GE(mills[i].time, unchuck_done[i]) << "part " << i;
  }
  EXPECT_EQ(sut.marked(), (std::set<std::string>{"lathe_idle", "mill_idle"}));
}

// ---------------------------------------------------------------------------------------------------
// Fig. 11: decomposition of a shared transition

TEST(Fig11Decomposition, DecomposedNetsSendTheSameCommandsAsTheSharedTransition) {
  auto complex = load_compiled("nets/fig11a_shared_transition.yaml");
  auto decomposed = load_compiled("nets/fig11b_decomposed.yaml");
  ASSERT_NE(complex, nullptr);
  ASSERT_NE(decomposed, nullptr);
  EXPECT_EQ(arcs_across_controllers(*complex), std::vector<std::string>{"handover"});
  EXPECT_TRUE(arcs_across_controllers(*decomposed).empty());
  Play a(complex, script_file("nets/fig11_decomposition.signals", *complex));
  Play b(decomposed, script_file("nets/fig11_decomposition.signals", *decomposed));
  a.run();
  b.run();
  EXPECT_EQ(b.commands, a.commands);
  EXPECT_EQ(b.sent("mobile.CARRY").size(), 3U);
  // The later hand-overs had to wait for the slow mobile robot in both nets.
  ASSERT_EQ(b.sent("mobile.CARRY").size(), 3U);
  EXPECT_EQ(b.sent("mobile.CARRY")[1].time, 8.0);
  EXPECT_EQ(a.marked(), (std::set<std::string>{"arm_idle", "mobile_idle"}));
  EXPECT_EQ(b.marked(), std::set<std::string>{"arm_idle"});
}

TEST(Fig11Decomposition, EachHandOverIsTakenOnce) {
  auto net = load_compiled("nets/fig11b_decomposed.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig11_decomposition.signals", *net));
  sut.run();
  EXPECT_EQ(sut.times_fired("mobile_offer"), 3U);
  EXPECT_EQ(sut.times_fired("arm_hand_over"), 3U);
  EXPECT_EQ(sut.times_fired("mobile_take_over"), 3U);
}

// ---------------------------------------------------------------------------------------------------
// Fig. 18: mutual exclusion

TEST(Fig18Mutex, BothControllersNeverHoldTheSharedVariableAtOnce) {
  auto net = load_compiled("nets/fig18_mutex.yaml");
  ASSERT_NE(net, nullptr);
  EXPECT_TRUE(net->place_mutex[static_cast<net::PlaceId>(net->find_place("subgoal_free"))]);
  Play sut(net, script_file("nets/fig18_mutex.signals", *net));
  bool exclusive = true;
  bool semaphore_conserved = true;
  bool contended = false;
  sut.each_firing = [&](const Play& p) {
    const std::uint32_t inside = p.tokens("write_subgoal") + p.tokens("read_subgoal");
    exclusive = exclusive && inside <= 1;
    semaphore_conserved = semaphore_conserved && inside + p.tokens("subgoal_free") == 1;
    contended = contended || (p.tokens("traj_wants") == 1 && p.tokens("read_subgoal") == 1) ||
                (p.tokens("track_wants") == 1 && p.tokens("write_subgoal") == 1);
  };
  sut.run();
  EXPECT_TRUE(exclusive);
  EXPECT_TRUE(semaphore_conserved);
  EXPECT_TRUE(contended) << "the script should make one controller wait for the other";
  EXPECT_GE(sut.times_fired("traj_p"), 4U);
  EXPECT_GE(sut.times_fired("track_p"), 4U);
  EXPECT_EQ(sut.marked(), (std::set<std::string>{"subgoal_free", "traj_idle", "track_idle"}));
}

// ---------------------------------------------------------------------------------------------------
// Fig. 19: alarm, stop and end signals between controllers

TEST(Fig19Signalling, TimeoutRaisesTheAlarmAndStopsTheActiveController) {
  auto net = load_compiled("nets/fig19_alarm_signalling.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig19_alarm.signals", *net));
  sut.run();
  EXPECT_EQ(sut.alarms, std::vector<std::string>{"timeout:track"});
  EXPECT_EQ(sut.alarm_times, std::vector<double>{5.0});
  EXPECT_EQ(sut.times_fired("track_timed_out"), 1U);
  EXPECT_EQ(sut.times_fired("goal_reached"), 0U);
  EXPECT_EQ(sut.times_fired("wheels_stop"), 1U);  // by the stop signal, not the end signal
  EXPECT_EQ(sut.times_fired("wheels_end"), 0U);
  const auto stops = sut.sent("wheels.STOP");
  ASSERT_EQ(stops.size(), 1U);
  ASSERT_FALSE(sut.sent("mobile.HANDLE_ALARM").empty());
  EXPECT_GT(stops[0].time, sut.sent("mobile.HANDLE_ALARM")[0].time);  // the alarm is processed first
  EXPECT_EQ(sut.marked(), (std::set<std::string>{"traj_idle", "track_idle", "wheels_idle"}));
  EXPECT_FALSE(sut.engine().signal(static_cast<net::SignalId>(net->find_signal("timeout:track"))));  // acknowledged
}

TEST(Fig19Signalling, MissionCannotRestartBeforeTheAlarmIsAcknowledged) {
  auto net = load_compiled("nets/fig19_alarm_signalling.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_text("at 0 set start\nat 1 clear start\nnever place:track\nauto * 0.5\n"
                            "at 10 set start\nat 20 ack timeout:track\n",
                            *net));
  sut.run();
  EXPECT_EQ(sut.firing_times("mission_start"), (std::vector<double>{0.0, 20.0}));
  EXPECT_EQ(sut.alarm_times, (std::vector<double>{5.0, 25.0}));  // the second mission times out too
}

TEST(Fig19Signalling, FinalGoalSendsEndSignalsAndStopsTheWheelsWithoutAlarm) {
  auto net = load_compiled("nets/fig19_alarm_signalling.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/fig19_end.signals", *net));
  sut.run();
  EXPECT_TRUE(sut.alarms.empty());
  EXPECT_EQ(sut.times_fired("goal_reached"), 1U);
  EXPECT_EQ(sut.times_fired("trajectory_end"), 1U);
  EXPECT_EQ(sut.times_fired("wheels_end"), 1U);
  EXPECT_EQ(sut.times_fired("wheels_stop"), 0U);
  EXPECT_TRUE(sut.sent("mobile.HANDLE_ALARM").empty());
  EXPECT_EQ(sut.sent("wheels.STOP").size(), 1U);
  EXPECT_EQ(sut.marked(), (std::set<std::string>{"traj_idle", "track_idle", "wheels_idle"}));
}

// ---------------------------------------------------------------------------------------------------
// The carrying task (Fig. 14, 17)

/// Durations of every command (as in nets/carrying.signals) and the goal sensing of the mobile robot.
const char* const CARRYING_DEVICES = R"(
on mobile_trajectory.PLAN_ROUTE clear mobile_trajectory.at_goal
on mobile_tracking.WRITE_LOCATION set mobile_trajectory.at_goal
auto * 0.5
auto vision.IDENTIFY 0.8
auto arm.GRASP 3.0
auto arm.LOAD 2.5
auto arm.HOME 2.0
auto mobile_tracking.TRACK 4.0
auto mobile.MOVE_TO 6.0
auto mobile.AVOID 2.5
)";

/// The places marked when the carrying cell is at rest: both robots home, mutexes and loops idle.
const std::set<std::string> CARRYING_AT_REST = {"arm_idle",
                                                "mobile_idle",
                                                "avoidance_idle",
                                                "to_station/subgoal_free",
                                                "to_station/location_free",
                                                "to_station/map_idle"};

/// Checks every firing of the carrying net: 1-safe (by Play), mutexes conserved, one part per load.
void watch_carrying(Play& sut, bool& mutexes_ok) {
  mutexes_ok = true;
  sut.each_firing = [&mutexes_ok](const Play& p) {
    const std::uint32_t subgoal = p.tokens("to_station/subgoal_free") + p.tokens("to_station/write_subgoal") +
                                  p.tokens("to_station/read_subgoal");
    const std::uint32_t location = p.tokens("to_station/location_free") + p.tokens("to_station/update_location") +
                                   p.tokens("to_station/check_location") + p.tokens("to_station/map_reading");
    mutexes_ok = mutexes_ok && subgoal == 1 && location == 1;
  };
}

class CarryingTaskWithParts : public ::testing::TestWithParam<int> {};

TEST_P(CarryingTaskWithParts, CarryingTaskDeliversEachPartOnceAndEndsHome) {
  const int parts = GetParam();
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  const std::string script = "at 0 set vision.parts_present\nat 0.5 set start\nat 1 clear start\n"
                             "on vision.IDENTIFY #" +
                             std::to_string(parts + 1) + " clear vision.parts_present\n" + CARRYING_DEVICES;
  Play sut(net, script_text(script, *net));
  bool mutexes_ok = false;
  watch_carrying(sut, mutexes_ok);
  const SimSummary summary = sut.run();
  const auto n = static_cast<std::size_t>(parts);
  EXPECT_EQ(summary.stop_reason, "quiescent");
  EXPECT_TRUE(sut.unsafe.empty()) << sut.unsafe.front();
  EXPECT_TRUE(mutexes_ok);
  EXPECT_TRUE(sut.alarms.empty());
  EXPECT_EQ(sut.times_fired("task_start"), 1U);
  EXPECT_EQ(sut.sent("vision.IDENTIFY").size(), n + 1);
  EXPECT_EQ(sut.sent("arm.GRASP").size(), n);
  EXPECT_EQ(sut.times_fired("start_loading"), n);
  EXPECT_EQ(sut.sent("arm.LOAD").size(), n);
  EXPECT_EQ(sut.times_fired("go_to_station"), n);
  EXPECT_EQ(sut.times_fired("part_delivered"), n);
  EXPECT_EQ(sut.sent("mobile.UNLOAD").size(), n);
  EXPECT_EQ(sut.times_fired("no_part_left"), 1U);
  EXPECT_EQ(sut.times_fired("go_home"), 1U);
  // Each part is delivered after it was loaded, and loaded before the next one.
  const auto loaded = sut.firing_times("end_loading");
  const auto delivered = sut.firing_times("part_delivered");
  ASSERT_EQ(loaded.size(), n);
  ASSERT_EQ(delivered.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_GT(delivered[i], loaded[i]);
    if (i + 1 < n) {
      EXPECT_LT(delivered[i], loaded[i + 1]);
    }
  }
  // Both robots home, the net waiting for the next start.
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
  EXPECT_TRUE(sut.engine().running_commands().empty());
  EXPECT_TRUE(blocked_by(sut.why("task_start"), Blocker::Kind::PERMISSIVE_FALSE, "start"));
}

INSTANTIATE_TEST_SUITE_P(Parts, CarryingTaskWithParts, ::testing::Values(1, 3, 5),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return std::to_string(param_info.param) + "Parts";
                         });

TEST(CarryingTask, WithNoPartBothRobotsGoHomeAtOnce) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_text(std::string("at 0.5 set start\nat 1 clear start\n") + CARRYING_DEVICES, *net));
  sut.run();
  EXPECT_EQ(sut.sent("vision.IDENTIFY").size(), 1U);
  EXPECT_TRUE(sut.sent("arm.GRASP").empty());
  EXPECT_EQ(sut.times_fired("go_to_station"), 0U);
  EXPECT_EQ(sut.times_fired("go_home"), 1U);
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
}

// The fault scenarios of issue 6 as the net prescribes them, played as a token game (the devices' own
// simulations of the same faults are tested with the plugins).
TEST(CarryingTask, APartThatSlipsInGraspIsLookedForAgainAndWithNoneLeftBothGoHome) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  const std::string script = std::string("at 0 set vision.parts_present\nat 0.5 set start\nat 1 clear start\n"
                                         "on vision.IDENTIFY #2 clear vision.parts_present\n") +
                             CARRYING_DEVICES + "auto place:grasp 3.0 failed\n";
  Play sut(net, script_text(script, *net));
  sut.run();
  EXPECT_EQ(sut.alarms, std::vector<std::string>{"failed:grasp"});
  EXPECT_EQ(sut.times_fired("slipped_in_grasp"), 1U);
  EXPECT_EQ(sut.times_fired("none_after_loss"), 1U);
  EXPECT_EQ(sut.times_fired("mobile_released"), 1U);
  EXPECT_EQ(sut.times_fired("part_delivered"), 0U);
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
  EXPECT_TRUE(sut.engine().running_commands().empty());
}

TEST(CarryingTask, APartThatSlipsInLoadingSendsTheArmBackToIdentification) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  // Two parts; the first slips while loaded, the second is delivered.
  const std::string script = std::string("at 0 set vision.parts_present\nat 0.5 set start\nat 1 clear start\n"
                                         "on vision.IDENTIFY #3 clear vision.parts_present\n") +
                             CARRYING_DEVICES + "auto place:loading 2.5 failed\n";
  Play sut(net, script_text(script, *net));
  sut.run();
  EXPECT_EQ(sut.times_fired("slipped_in_loading"), 2U) << "every loading fails in this script";
  EXPECT_EQ(sut.times_fired("part_delivered"), 0U);
  EXPECT_EQ(sut.times_fired("go_home"), 1U);
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
}

TEST(CarryingTask, ALostRadioLinkHaltsTheMobileRobotUntilTheOperatorResumesIt) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  // One part. The first movement to the depository is cut off by the link loss; the operator resumes it.
  const std::string script = std::string("at 0 set vision.parts_present\nat 0.5 set start\nat 1 clear start\n"
                                         "on vision.IDENTIFY #2 clear vision.parts_present\n"
                                         "at 20 status to_depository failed\n"
                                         "at 30 ack failed:to_depository\nat 30 set resume\nat 31 clear resume\n") +
                             CARRYING_DEVICES + "auto place:to_depository 15\n";
  Play sut(net, script_text(script, *net));
  sut.run();
  EXPECT_EQ(sut.alarms, std::vector<std::string>{"failed:to_depository"});
  EXPECT_EQ(sut.times_fired("link_lost_to_depository"), 1U);
  EXPECT_EQ(sut.times_fired("mobile_resumed"), 1U);
  const auto lost = sut.firing_times("link_lost_to_depository");
  const auto resumed = sut.firing_times("mobile_resumed");
  ASSERT_EQ(lost.size(), 1U);
  ASSERT_EQ(resumed.size(), 1U);
  EXPECT_GE(resumed[0], 30.0) << "the robot stays halted until the operator resumes it";
  EXPECT_EQ(sut.times_fired("part_delivered"), 1U);
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
}

TEST(CarryingTask, NothingMovesBeforeStart) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_text(std::string("at 0 set vision.parts_present\n") + CARRYING_DEVICES, *net));
  const SimSummary summary = sut.run();
  EXPECT_EQ(summary.firings, 0U);
  EXPECT_TRUE(sut.commands.empty());
  const auto why = sut.why("task_start");
  ASSERT_EQ(why.size(), 1U);
  EXPECT_TRUE(blocked_by(why, Blocker::Kind::PERMISSIVE_FALSE, "start"));
}

TEST(CarryingTask, SecondStartRunsTheTaskAgain) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  // Two parts, then (long after both robots are home) two more parts and a second start.
  const std::string script = std::string(
                                 "at 0 set vision.parts_present\nat 0.5 set start\nat 1 clear start\n"
                                 "on vision.IDENTIFY #3 clear vision.parts_present\n"
                                 "at 500 set vision.parts_present\nat 500.5 set start\nat 501 clear start\n"
                                 "on vision.IDENTIFY #6 clear vision.parts_present\n") +
                             CARRYING_DEVICES;
  Play sut(net, script_text(script, *net));
  bool mutexes_ok = false;
  watch_carrying(sut, mutexes_ok);
  sut.run();
  EXPECT_TRUE(sut.unsafe.empty()) << sut.unsafe.front();
  EXPECT_TRUE(mutexes_ok);
  const auto starts = sut.firing_times("task_start");
  ASSERT_EQ(starts.size(), 2U);
  EXPECT_EQ(starts[1], 500.5);
  EXPECT_EQ(sut.times_fired("part_delivered"), 4U);
  EXPECT_EQ(sut.times_fired("go_home"), 2U);
  // Between the two runs the cell was at rest: the first run ended well before the second start.
  const auto homes = sut.firing_times("mobile_home");
  ASSERT_EQ(homes.size(), 2U);
  EXPECT_LT(homes[0], 500.0);
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
}

TEST(CarryingTask, DemoScriptShowsThreePartCyclesAndEndsHome) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/carrying.signals", *net));
  bool mutexes_ok = false;
  watch_carrying(sut, mutexes_ok);
  const SimSummary summary = sut.run();
  EXPECT_EQ(summary.stop_reason, "quiescent");
  EXPECT_TRUE(mutexes_ok);
  EXPECT_EQ(sut.times_fired("part_delivered"), 3U);
  EXPECT_EQ(sut.sent("arm.LOAD").size(), 3U);
  EXPECT_GE(sut.sent("mobile.AVOID").size(), 6U);  // obstacle avoidance repeats on every trip
  // The first trip to the station takes two subgoals, later ones one (the script's goal sensing).
  EXPECT_EQ(sut.sent("mobile_tracking.TRACK").size(), 4U);
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
}

TEST(CarryingTask, ArmIdentifiesTheNextPartWhileTheMobileRobotDelivers) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  Play sut(net, script_file("nets/carrying.signals", *net));
  bool overlapped = false;
  sut.each_firing = [&](const Play& p) {
    overlapped = overlapped || ((p.tokens("identification") + p.tokens("grasp")) == 1 &&
                                (p.tokens("to_depository") + p.tokens("unloading")) == 1);
  };
  sut.run();
  EXPECT_TRUE(overlapped);
}

TEST(CarryingTask, StaysOneSafeAndNeverStopsUnderRandomSignals) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  for (std::uint64_t seed : {1U, 2U, 3U}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    SimOptions options;
    options.random = true;
    options.seed = seed;
    options.max_firings = 4000;
    options.max_time = 20000;
    Play sut(net, SimScript{}, options);
    bool mutexes_ok = false;
    watch_carrying(sut, mutexes_ok);
    const SimSummary summary = sut.run();
    EXPECT_EQ(summary.stop_reason, "step limit") << "a deadlock would stop the firings before the limit";
    EXPECT_TRUE(sut.unsafe.empty()) << sut.unsafe.front();
    EXPECT_TRUE(mutexes_ok);
    EXPECT_GE(sut.times_fired("task_start"), 2U);
    EXPECT_GE(sut.times_fired("part_delivered"), 2U);
    EXPECT_GE(sut.times_fired("no_part_left"), 2U);
  }
}


TEST(CarryingTask, BlockedMobileRobotTurnsInPlaceAndStillDeliversEveryPart) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  // The second trip to the station is blocked: its TRACK command (18.3 to 22.3 s) fails at t = 20.
  const std::string script = std::string(
                                 "at 0 set vision.parts_present\nat 0.5 set start\nat 1 clear start\n"
                                 "on vision.IDENTIFY #4 clear vision.parts_present\n"
                                 "at 20 status to_station/track_subgoal failed\n") +
                             CARRYING_DEVICES;
  Play sut(net, script_text(script, *net));
  bool mutexes_ok = false;
  watch_carrying(sut, mutexes_ok);
  sut.run();
  EXPECT_TRUE(mutexes_ok);
  EXPECT_EQ(sut.alarms, std::vector<std::string>{"failed:to_station/track_subgoal"});
  EXPECT_EQ(sut.times_fired("to_station/blocked"), 1U);
  ASSERT_EQ(sut.sent("mobile_tracking.TURN_IN_PLACE").size(), 1U);
  // The subgoal is written again after the turn, then tracked again.
  const double turned = sut.sent("mobile_tracking.TURN_IN_PLACE")[0].time;
  const auto tracks = sut.sent("mobile_tracking.TRACK");
  EXPECT_TRUE(std::any_of(tracks.begin(), tracks.end(), [&](const SentCommand& c) { return c.time > turned; }));
  EXPECT_EQ(sut.times_fired("part_delivered"), 3U);
  EXPECT_EQ(sut.marked(), CARRYING_AT_REST);
}

/// The reachability graph of a `ce` net with its signal and status gates free (either value at any time)
/// and its `place:` gates exact: the reading of "live and deadlock-free with its gates free".
struct FreeGateGraph {
  std::vector<std::string> markings;                      ///< one byte per place
  std::vector<std::vector<std::pair<net::TransitionId, std::size_t>>> edges;
  std::vector<std::string> contacts;                      ///< "transition at marking #i"
  bool complete = true;
};

FreeGateGraph explore_with_free_gates(const net::CompiledNet& net, std::size_t max_states = 200000) {
  FreeGateGraph g;
  std::map<std::string, std::size_t> index;
  std::string start(net.place_count(), '\0');
  for (net::PlaceId p = 0; p < net.place_count(); ++p) start[p] = static_cast<char>(net.initial[p]);
  index[start] = 0;
  g.markings.push_back(start);
  g.edges.emplace_back();
  for (std::size_t i = 0; i < g.markings.size(); ++i) {
    if (g.markings.size() > max_states) {
      g.complete = false;
      break;
    }
    for (net::TransitionId t = 0; t < net.transition_count(); ++t) {
      const std::string m = g.markings[i];
      bool ready = true;
      for (const auto* arcs : {&net.inputs[t], &net.reads[t]}) {
        for (const auto& a : *arcs) ready = ready && m[a.place] != 0;
      }
      for (const auto& gate : net.permissive[t]) ready = ready && (gate.kind != net::GateKind::PLACE || m[gate.index] != 0);
      for (const auto& gate : net.inhibitive[t]) ready = ready && (gate.kind != net::GateKind::PLACE || m[gate.index] == 0);
      if (!ready) continue;
      bool room = true;
      for (const auto& a : net.outputs[t]) room = room && m[a.place] == 0;
      if (!room) {
        g.contacts.push_back(net.transition_ids[t] + " at marking #" + std::to_string(i));
        continue;
      }
      std::string next = m;
      for (const auto& a : net.inputs[t]) next[a.place] = 0;
      for (const auto& a : net.outputs[t]) next[a.place] = 1;
      auto [it, fresh] = index.emplace(next, g.markings.size());
      if (fresh) {
        g.markings.push_back(next);
        g.edges.emplace_back();
      }
      g.edges[i].emplace_back(t, it->second);
    }
  }
  return g;
}

TEST(CarryingTask, IsLiveDeadlockFreeAndContactFreeWithItsGatesFree) {
  auto net = load_compiled("nets/carrying.yaml");
  ASSERT_NE(net, nullptr);
  ASSERT_TRUE(net->is_condition_event());
  const FreeGateGraph g = explore_with_free_gates(*net);
  ASSERT_TRUE(g.complete);
  EXPECT_GT(g.markings.size(), 50U);
  EXPECT_TRUE(g.contacts.empty()) << "contact: " << g.contacts.front();
  std::set<net::TransitionId> fired;
  std::vector<std::vector<std::size_t>> back(g.markings.size());
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    EXPECT_FALSE(g.edges[i].empty()) << "dead marking #" << i;
    for (const auto& [t, j] : g.edges[i]) {
      fired.insert(t);
      back[j].push_back(i);
    }
  }
  EXPECT_EQ(fired.size(), net->transition_count()) << "every transition can fire";
  // The initial marking (both robots home, waiting for start) can be reached again from every marking:
  // with every transition firable somewhere, the net is live.
  std::vector<bool> reaches_home(g.markings.size(), false);
  std::vector<std::size_t> todo = {0};
  reaches_home[0] = true;
  while (!todo.empty()) {
    const std::size_t j = todo.back();
    todo.pop_back();
    for (std::size_t i : back[j]) {
      if (!reaches_home[i]) {
        reaches_home[i] = true;
        todo.push_back(i);
      }
    }
  }
  EXPECT_EQ(std::count(reaches_home.begin(), reaches_home.end(), true), static_cast<std::ptrdiff_t>(g.markings.size()));
}

TEST(Fig09LoopWithoutToken, EvenWithGatesFreeTheFixtureHandOverDeadlocks) {
  auto net = load_compiled("nets/fig09a_loop_without_token.yaml");
  ASSERT_NE(net, nullptr);
  const FreeGateGraph g = explore_with_free_gates(*net);
  std::size_t dead = 0;
  for (const auto& e : g.edges) dead += e.empty() ? 1 : 0;
  EXPECT_EQ(g.markings.size(), 9U);  // each robot idle, fetching or ready; both ready is the one dead end
  EXPECT_EQ(dead, 1U);
}

TEST(CarryingTask, HasNoContactAndFiresTheSameUnderPtSemantics) {
  // A contact (a transition held back only because an output place is still marked) would let a `pt`
  // run put two tokens into that place. Random signals and durations, several seeds.
  auto ce = load_compiled("nets/carrying.yaml");
  auto pt = load_compiled_pt("nets/carrying.yaml");
  ASSERT_NE(ce, nullptr);
  ASSERT_NE(pt, nullptr);
  for (std::uint64_t seed : {4U, 5U, 6U}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    SimOptions options;
    options.random = true;
    options.seed = seed;
    options.max_firings = 3000;
    options.max_time = 20000;
    Play as_ce(ce, SimScript{}, options);
    Play as_pt(pt, SimScript{}, options);
    as_pt.bounds = ce->capacity;
    as_ce.run();
    as_pt.run();
    EXPECT_TRUE(as_pt.unsafe.empty()) << "contact: " << as_pt.unsafe.front();
    EXPECT_EQ(as_pt.fired, as_ce.fired);
  }
}

}  // namespace
}  // namespace cellnet::engine
