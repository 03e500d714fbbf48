// SPDX-License-Identifier: Apache-2.0
// A split cell started part by part: the launcher's reload phases and its passing on of stops, over DDS.
#include "split/lone_part.hpp"

#include <filesystem>
#include <fstream>

#include "cellnet/base/hash.hpp"
#include "cellnet/base/text_file.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/net/identity.hpp"
#include "dds_loader.hpp"
#include "supervisor/reload.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

/// How long a phase another part sent may take on this part's control socket: a prepare analyses the whole
/// net (the coordinator waits 30 s for it), a commit waits for the engine thread.
constexpr auto SERVE_LIMIT = std::chrono::seconds(40);

}  // namespace

std::string reloaded_net_path(const std::string& journal, const std::string& part_cell,
                              const std::string& sent_path, const std::string& text) {
  const std::string name = std::filesystem::path(sent_path).filename().string();
  const std::string stamp = base::to_hex(base::fnv1a64(text));
  if (!journal.empty()) {
    std::error_code error;
    const auto absolute = std::filesystem::absolute(journal, error);
    return (error ? journal : absolute.lexically_normal().string()) + "." + stamp + "." + name;
  }
  return (std::filesystem::temp_directory_path() / ("cellnet-" + part_cell + "." + stamp + "." + name))
      .string();
}

LonePart::LonePart(const CellConfig& whole, const LoadedSplit& split, std::size_t me, std::string journal,
                   std::ostream& log)
    : whole_(whole), me_(me), journal_(std::move(journal)), log_(log) {
  running_.config = &whole_;
  running_.plan = split.plan;
  running_.identity = NetIdentity{split.net.name, split.net.file, net::content_hash(split.net), 0};
  for (const auto& p : split.plan.parts) {
    controllers_.push_back(p.controller);
    running_.part_cells.push_back(part_cell_name(whole_.cell, p.controller));
  }
}

ipc::Result<bool> LonePart::open(const ipc::DdsSettings& settings) {
  auto dds = dds_library("a part started alone with `split.transport: dds`");
  if (!dds) return dds.error();
  auto relay = dds.value()->open_control_relay(whole_.cell, controllers_, me_, settings,
                                               [this](const json& request) { return serve(request); });
  if (!relay) return relay.error();
  relay_ = std::move(relay).value();
  return true;
}

json LonePart::coordinate(const json& args, const AskSelf& self) {
  json sent = args;
  if (!sent.contains("text") && sent.contains("path") && sent["path"].is_string()) {
    // The other machines may not have the file: they get its text.
    auto text = base::read_text_file(sent["path"].get<std::string>());
    if (!text) throw ipc::ControlError("refused", sent["path"].get<std::string>() + ": cannot be read");
    sent["text"] = std::move(*text);
  }
  RunningSplit running;
  {
    std::lock_guard lock(mutex_);
    running = running_;
  }
  running.ask = [this, &self](std::size_t part, const json& request,
                              std::chrono::milliseconds limit) -> ipc::Result<json> {
    if (part == me_) return self(request);
    return relay_->request(part, request, limit);
  };
  json answer = reload_split_cell(running, sent, log_);
  running.ask = nullptr;
  std::lock_guard lock(mutex_);
  running_ = std::move(running);
  return answer;
}

void LonePart::pass_on_stop(const std::string& alarm) {
  const json stop{{"verb", "stop_devices"}, {"args", {{"alarm", alarm}, {"controller", controllers_[me_]}}}};
  for (std::size_t i = 0; i < controllers_.size(); ++i) {
    if (i == me_) continue;
    if (!relay_->tell(i, stop)) {
      log_ << "controller " << controllers_[i] << " could not be told to stop over DDS\n";
    }
  }
}

json LonePart::serve(json request) {
  const std::string verb = request.value("verb", std::string());
  if ((verb != "split_reload" && verb != "stop_devices") || !request.contains("args") ||
      !request["args"].is_object()) {
    return ipc::control_error_answer(
        "unknown_verb", "only a stop passed on and the phases of a split cell's reload come over DDS");
  }
  json& args = request["args"];
  const std::string phase = args.value("phase", std::string());
  if (phase == "prepare" && args.contains("text") && args["text"].is_string() && args.contains("path") &&
      args["path"].is_string()) {
    const std::string text = args["text"];
    const std::string stored =
        reloaded_net_path(journal_, part_cell_name(whole_.cell, controllers_[me_]), args["path"], text);
    std::ofstream out(stored, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) return ipc::control_error_answer("refused", "cannot store the new net's text in " + stored);
    args["path"] = stored;  // this part's journal names the copy, which its --resume finds
    std::lock_guard lock(mutex_);
    prepared_ = args;
  }
  const auto answer = ipc::control_request(
      ipc::control_socket_path(ipc::segment_name(part_cell_name(whole_.cell, controllers_[me_]))), request,
      SERVE_LIMIT);
  if (!answer) return ipc::control_error_answer("failed", answer.error().message);
  if (phase == "commit" && answer.value().value("ok", false)) {
    json prepared;
    {
      std::lock_guard lock(mutex_);
      prepared = prepared_;
    }
    take_prepared(prepared);
  }
  return answer.value();
}

void LonePart::take_prepared(const json& args) {
  try {
    const ReloadRequest request = read_reload_request(args);
    SplitPlanResult split = plan_split(whole_, request.net);
    if (!split.plan) return;  // cannot be: this part's prepare split it
    std::lock_guard lock(mutex_);
    running_.plan = std::move(*split.plan);
    running_.identity = NetIdentity{request.net.name, request.path, net::content_hash(request.net),
                                    running_.identity.generation + 1};
  } catch (const ipc::ControlError& e) {
    log_ << "reload: the split after the reload could not be read again: " << e.what() << "\n";
  }
}

}  // namespace cellnet::runtime::detail
