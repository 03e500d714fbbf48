// SPDX-License-Identifier: Apache-2.0
// The split launcher's reload of a split cell: every controller's part swapped at one point, or none.
//
// The consistent point (README "Reload of a split cell"): every part is held (nothing fires, no new gate
// message goes out), and the gate messages already sent have all been applied (the parts' sent and received
// sums match twice in a row, nothing pending or backlogged). No handshake is then half done across the swap:
// each part's mirrors hold what their owners hold, and no message numbered by the old split is on its way.
#include "split/split_reload.hpp"

#include <chrono>
#include <future>
#include <thread>

#include "cellnet/base/hash.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/net/identity.hpp"
#include "supervisor/reload.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

/// A part analyses the whole new net: allow it what the whole cell's client allows a reload.
constexpr auto PREPARE_LIMIT = std::chrono::seconds(30);
/// A phase on a part's engine thread (a commit waits up to 20 s for it).
constexpr auto PHASE_LIMIT = std::chrono::seconds(25);
/// How long the gate messages may take to come to rest, polled this often.
constexpr auto REST_LIMIT = std::chrono::seconds(10);
constexpr auto REST_POLL = std::chrono::milliseconds(20);

/// One part's answer to a phase: its result, or why not.
struct PhaseAnswer {
  json result;
  std::string refusal;  ///< empty when it took the phase
};

/// Part `part`'s control socket on this machine.
ipc::Result<json> ask_control_socket(const RunningSplit& running, std::size_t part, const json& request,
                                     std::chrono::milliseconds limit) {
  return ipc::control_request(ipc::control_socket_path(ipc::segment_name(running.part_cells[part])), request, limit);
}

PhaseAnswer ask_phase(const RunningSplit& running, std::size_t part, const std::string& phase, json args,
                      std::chrono::milliseconds limit) {
  args["phase"] = phase;
  const json request{{"verb", "split_reload"}, {"args", args}};
  auto answer = running.ask ? running.ask(part, request, limit) : ask_control_socket(running, part, request, limit);
  if (!answer) return {nullptr, answer.error().message};
  if (!answer.value().value("ok", false)) {
    const json error = answer.value().value("error", json::object());
    return {nullptr, error.value("message", std::string("refused"))};
  }
  return {answer.value()["result"], {}};
}

class SplitReload {
 public:
  SplitReload(RunningSplit& running, std::ostream& log) : running_(running), log_(log) {}

  json run(const json& args) {
    ReloadRequest request = read_reload_request(args);
    SplitPlan next = split_like_the_running_one(request);
    // Phase 1: every part prepares (loads, splits, checks and analyses) while the cell goes on running.
    // All at once: each analyses the whole net, which takes a while, in a process of its own.
    std::vector<std::future<PhaseAnswer>> prepared;
    for (std::size_t i = 0; i < parts(); ++i) {
      prepared.push_back(std::async(std::launch::async, [this, i, &args] {
        return ask_phase(running_, i, "prepare", args, PREPARE_LIMIT);
      }));
    }
    json answers = json::array();
    std::string refusals;
    for (std::size_t i = 0; i < parts(); ++i) {
      PhaseAnswer a = prepared[i].get();
      if (a.refusal.empty()) {
        answers.push_back(std::move(a.result));
      } else {
        refusals += "\ncontroller " + controller(i) + " refused:\n" + a.refusal;
      }
    }
    if (!refusals.empty()) refuse(refusals);
    // Phase 2: hold every part, let the gate messages come to rest, have each check its frozen state.
    for_each_part("hold");
    wait_for_rest();
    for (std::size_t i = 0; i < parts(); ++i) {
      const PhaseAnswer a = ask_phase(running_, i, "check", json::object(), PHASE_LIMIT);
      if (!a.refusal.empty()) refusals += "\ncontroller " + controller(i) + " refused:\n" + a.refusal;
    }
    if (!refusals.empty()) refuse(refusals);
    // The consistent point: every part swaps, then sends its gates afresh under the new split, and only once
    // those are applied everywhere does any part fire again.
    std::string failures;
    json results = json::array();
    for (std::size_t i = 0; i < parts(); ++i) {
      PhaseAnswer a = ask_phase(running_, i, "commit", json::object(), PHASE_LIMIT);
      if (!a.refusal.empty()) failures += "\ncontroller " + controller(i) + ": " + a.refusal;
      results.push_back({{"controller", controller(i)}, {"prepared", answers[i]}, {"swap", a.result}});
    }
    for_each_part("send");
    if (!rest_within_limit()) log_ << "reload: the gate messages sent afresh did not come to rest in time\n";
    for_each_part("release");
    if (!failures.empty()) {
      // Only a part that died or whose engine stalled between check and commit gets here.
      log_ << "RELOAD of the split cell failed part-way:" << failures << "\n";
      throw ipc::ControlError("failed", "the reload failed part-way (see `cellnet status` of each part):" + failures);
    }
    return answer(request, std::move(next), results);
  }

 private:
  [[nodiscard]] std::size_t parts() const { return running_.part_cells.size(); }
  [[nodiscard]] const std::string& controller(std::size_t i) const { return running_.plan.parts[i].controller; }

  /// The new net's split, refused unless it has the running one's controllers (in order: the transport numbers
  /// them) with the same devices (each runs in its controller's process).
  SplitPlan split_like_the_running_one(const ReloadRequest& request) const {
    SplitPlanResult split = plan_split(*running_.config, request.net);
    if (!split.plan) {
      std::string text;
      for (const auto& e : split.errors) text += "\n" + e;
      throw ipc::ControlError("refused", "the new net cannot be split by controller; the old net keeps running:" + text);
    }
    const SplitPlan& now = running_.plan;
    auto names = [](const SplitPlan& plan) {
      std::string out;
      for (const auto& p : plan.parts) out += (out.empty() ? "" : ", ") + p.controller;
      return out;
    };
    if (names(*split.plan) != names(now)) {
      throw ipc::ControlError("refused", request.path + ": the new net's controllers are " + names(*split.plan) +
                                             ", the running cell's " + names(now) +
                                             "; a reload keeps the controllers (start the cell anew for others)");
    }
    for (std::size_t i = 0; i < now.parts.size(); ++i) {
      if (split.plan->parts[i].devices != now.parts[i].devices) {
        throw ipc::ControlError("refused", request.path + ": controller " + now.parts[i].controller +
                                               " would host other devices; a reload keeps each device with its "
                                               "controller (its process hosts it)");
      }
    }
    return std::move(*split.plan);
  }

  /// Every part takes `phase`; one that does not calls the reload off in all of them.
  void for_each_part(const std::string& phase) {
    for (std::size_t i = 0; i < parts(); ++i) {
      const PhaseAnswer a = ask_phase(running_, i, phase, json::object(), PHASE_LIMIT);
      if (a.refusal.empty()) continue;
      if (phase == "send" || phase == "release") {
        log_ << "reload: controller " << controller(i) << " did not take '" << phase << "': " << a.refusal << "\n";
        continue;
      }
      abort_all();
      throw ipc::ControlError("refused", "controller " + controller(i) + " did not take '" + phase +
                                             "': " + a.refusal + "; no controller swapped");
    }
  }

  /// True once every part holds nothing to apply or send and the sums of sent and received match, twice alike.
  bool rest_within_limit() {
    const auto deadline = std::chrono::steady_clock::now() + REST_LIMIT;
    json last;
    while (std::chrono::steady_clock::now() < deadline) {
      std::uint64_t sent = 0;
      std::uint64_t received = 0;
      bool busy = false;
      for (std::size_t i = 0; i < parts(); ++i) {
        const PhaseAnswer a = ask_phase(running_, i, "census", json::object(), PHASE_LIMIT);
        if (!a.refusal.empty()) return false;
        sent += a.result.value("sent", std::uint64_t{0});
        received += a.result.value("received", std::uint64_t{0});
        busy = busy || a.result.value("pending", true) || a.result.value("backlogged", true);
      }
      const json now{sent, received};
      if (!busy && sent == received && now == last) return true;
      last = busy ? json() : now;
      std::this_thread::sleep_for(REST_POLL);
    }
    return false;
  }

  void wait_for_rest() {
    if (rest_within_limit()) return;
    abort_all();
    throw ipc::ControlError("busy", "the gate messages between the controllers did not come to rest within " +
                                        std::to_string(REST_LIMIT.count()) + " s; no controller swapped");
  }

  void abort_all() {
    for (std::size_t i = 0; i < parts(); ++i) (void)ask_phase(running_, i, "abort", json::object(), PHASE_LIMIT);
  }

  [[noreturn]] void refuse(const std::string& refusals) {
    abort_all();
    log_ << "RELOAD refused: no controller swapped;" << refusals << "\n";
    throw ipc::ControlError("refused", "split cell '" + running_.config->cell +
                                           "' keeps its net: every controller must take the new one, and not all "
                                           "did (no controller swapped):" + refusals);
  }

  json answer(const ReloadRequest& request, SplitPlan next, const json& results) {
    const NetIdentity old = running_.identity;
    running_.identity = NetIdentity{request.net.name, request.path, net::content_hash(request.net), old.generation + 1};
    running_.plan = std::move(next);
    const NetIdentity& now = running_.identity;
    bool partial = false;
    json warnings = json::array();
    for (const auto& r : results) {
      partial = partial || r["prepared"].value("partial", false);
      if (warnings.empty()) warnings = r["prepared"].value("warnings", json::array());
    }
    log_ << "RELOAD generation " << now.generation << " of the split cell: net " << old.name << " ("
         << base::to_hex(old.hash) << ") -> " << now.name << " (" << base::to_hex(now.hash) << ") from " << now.file
         << ", every controller swapped at one point\n";
    log_.flush();
    return {{"generation", now.generation},
            {"old", {{"name", old.name}, {"hash", base::to_hex(old.hash)}}},
            {"new", {{"name", now.name}, {"hash", base::to_hex(now.hash)}, {"file", now.file}}},
            {"partial", partial},
            {"warnings", warnings},
            {"controllers", results}};
  }

  RunningSplit& running_;
  std::ostream& log_;
};

}  // namespace

json reload_split_cell(RunningSplit& running, const json& args, std::ostream& log) {
  return SplitReload(running, log).run(args);
}

}  // namespace cellnet::runtime::detail
