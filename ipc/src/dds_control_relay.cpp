// SPDX-License-Identifier: Apache-2.0
// Control requests between the parts of a split cell over Cyclone DDS's C API: JSON texts in String samples,
// a request topic and an answer topic per controller, answered on the relay's own thread.
#include "cellnet/ipc/dds_control_relay.hpp"

#include <dds/dds.h>

#include <cassert>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <utility>

#include "dds_domain.hpp"
#include "std_msgs.h"

namespace cellnet::ipc {
namespace {

using detail::dds_error;
using nlohmann::json;

/// Samples taken per dds_take call; a listener takes until none is left.
constexpr std::uint32_t take_batch = 8;

/// Every request and answer must arrive (reliable, keep-all); none is kept for a reader that comes later
/// (volatile): a request is written only once its reader matched, and a late answer is of no use.
dds_qos_t* relay_qos() {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  return qos;
}

/// The JSON texts a reader holds, in order (a text that is not JSON is dropped: not our protocol).
std::vector<json> take_texts(dds_entity_t reader) {
  std::vector<json> out;
  for (;;) {
    void* samples[take_batch] = {};  // null: Cyclone lends its own samples
    dds_sample_info_t infos[take_batch];
    const dds_return_t n = dds_take(reader, samples, infos, take_batch, take_batch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      const auto* message = static_cast<const std_msgs_msg_dds__String_*>(samples[i]);
      if (!infos[i].valid_data || message->data == nullptr) continue;
      json parsed = json::parse(message->data, nullptr, false);
      if (parsed.is_object()) out.push_back(std::move(parsed));
    }
    dds_return_loan(reader, samples, n);
  }
  return out;
}

bool write_text(dds_entity_t writer, const json& message) {
  const std::string text = message.dump();
  const std_msgs_msg_dds__String_ sample{const_cast<char*>(text.c_str())};  // dds_write only reads it
  return dds_write(writer, &sample) >= 0;
}

}  // namespace

std::string dds_control_topic(std::string_view cell, std::string_view controller) {
  return detail::cell_topic(cell, "control", controller);
}

std::string dds_control_reply_topic(std::string_view cell, std::string_view controller) {
  return detail::cell_topic(cell, "control_reply", controller);
}

struct DdsControlRelay::State {
  detail::DdsParticipant participant;
  std::vector<std::string> controllers;
  std::size_t me = 0;
  std::vector<dds_entity_t> request_writers;  ///< per controller (0 for me)
  std::vector<dds_entity_t> answer_writers;   ///< per controller (0 for me)
  dds_entity_t requests = 0;                  ///< reader of the requests to me
  dds_entity_t answers = 0;                   ///< reader of the answers to my requests
  Serve serve;

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<json> inbox;              ///< requests to serve
  std::map<std::uint64_t, json> done;  ///< answers to requests still waited for
  std::uint64_t next_id = 0;
  std::set<std::uint64_t> waited;  ///< ids of requests still waited for
  bool stopping = false;
  std::thread server;

  void on_requests() {
    auto texts = take_texts(requests);
    if (texts.empty()) return;
    std::lock_guard lock(mutex);
    for (auto& t : texts) inbox.push_back(std::move(t));
    changed.notify_all();
  }

  void on_answers() {
    auto texts = take_texts(answers);
    std::lock_guard lock(mutex);
    for (auto& t : texts) {
      const auto id = t.value("id", std::uint64_t{0});
      if (waited.count(id) != 0) done[id] = std::move(t["answer"]);  // a late one (timed out) is dropped
    }
    changed.notify_all();
  }

  /// The server thread: answers each request in turn, to the controller that asked.
  void serve_requests() {
    for (;;) {
      json next;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [this] { return stopping || !inbox.empty(); });
        if (stopping) return;
        next = std::move(inbox.front());
        inbox.pop_front();
      }
      const std::string from = next.value("from", std::string());
      std::size_t to = controllers.size();
      for (std::size_t i = 0; i < controllers.size(); ++i) {
        if (controllers[i] == from && i != me) to = i;
      }
      if (to == controllers.size()) continue;  // from no controller of this cell
      json answer = serve(next.value("request", json::object()));
      (void)write_text(answer_writers[to], {{"id", next.value("id", std::uint64_t{0})},
                                            {"from", controllers[me]},
                                            {"answer", std::move(answer)}});
    }
  }
};

/// The C callbacks of the two readers' listeners (on a DDS thread).
struct RelayCallbacks {
  static void requests(dds_entity_t, void* arg) { static_cast<DdsControlRelay::State*>(arg)->on_requests(); }
  static void answers(dds_entity_t, void* arg) { static_cast<DdsControlRelay::State*>(arg)->on_answers(); }
};

DdsControlRelay::DdsControlRelay() : state_(std::make_unique<State>()) {}

DdsControlRelay::~DdsControlRelay() {
  {
    std::lock_guard lock(state_->mutex);
    state_->stopping = true;
  }
  state_->changed.notify_all();
  if (state_->server.joinable()) state_->server.join();
  state_->participant.close();  // waits for a listener that is running
}

Result<std::unique_ptr<DdsControlRelay>> DdsControlRelay::open(std::string_view cell,
                                                               const std::vector<std::string>& controllers,
                                                               std::size_t me, const DdsSettings& settings,
                                                               Serve serve) {
  assert(me < controllers.size());
  std::unique_ptr<DdsControlRelay> sut(new DdsControlRelay());
  State& s = *sut->state_;
  s.controllers = controllers;
  s.me = me;
  s.serve = std::move(serve);
  if (auto joined = s.participant.open(settings); !joined) return joined.error();
  dds_qos_t* qos = relay_qos();
  auto endpoint = [&](bool writer, const std::string& name, dds_listener_t* listener) {
    return s.participant.endpoint(writer, std_msgs_msg_dds__String__desc, name, qos, listener);
  };
  dds_listener_t* on_requests = dds_create_listener(&s);
  dds_lset_data_available(on_requests, RelayCallbacks::requests);
  dds_listener_t* on_answers = dds_create_listener(&s);
  dds_lset_data_available(on_answers, RelayCallbacks::answers);
  auto made = [&]() -> Result<bool> {
    s.request_writers.assign(controllers.size(), 0);
    s.answer_writers.assign(controllers.size(), 0);
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      if (i == me) continue;
      auto request = endpoint(true, dds_control_topic(cell, controllers[i]), nullptr);
      if (!request) return request.error();
      s.request_writers[i] = request.value();
      auto answer = endpoint(true, dds_control_reply_topic(cell, controllers[i]), nullptr);
      if (!answer) return answer.error();
      s.answer_writers[i] = answer.value();
    }
    auto answers = endpoint(false, dds_control_reply_topic(cell, controllers[me]), on_answers);
    if (!answers) return answers.error();
    s.answers = answers.value();
    auto requests = endpoint(false, dds_control_topic(cell, controllers[me]), on_requests);
    if (!requests) return requests.error();
    s.requests = requests.value();
    return true;
  }();
  dds_delete_listener(on_requests);
  dds_delete_listener(on_answers);
  dds_delete_qos(qos);
  if (!made) return made.error();
  s.server = std::thread([&s] { s.serve_requests(); });
  s.on_requests();  // what came before the listener was set
  return sut;
}

namespace {

bool reader_matched(dds_entity_t writer) {
  dds_publication_matched_status_t matched{};
  return dds_get_publication_matched_status(writer, &matched) >= 0 && matched.current_count > 0;
}

}  // namespace

bool DdsControlRelay::tell(std::size_t to, const json& request) {
  State& s = *state_;
  assert(to < s.controllers.size() && to != s.me);
  if (!reader_matched(s.request_writers[to])) return false;
  std::uint64_t id = 0;
  {
    std::lock_guard lock(s.mutex);
    id = ++s.next_id;  // not waited for: its answer is dropped
  }
  return write_text(s.request_writers[to], {{"id", id}, {"from", s.controllers[s.me]}, {"request", request}});
}

Result<json> DdsControlRelay::request(std::size_t to, const json& request, std::chrono::milliseconds limit) {
  State& s = *state_;
  assert(to < s.controllers.size() && to != s.me);
  const std::string& name = s.controllers[to];
  if (!reader_matched(s.request_writers[to])) {
    return Error{ErrorCode::NO_SUCH_CELL,
                 "controller " + name +
                     " is not reachable over DDS (no reader of its control topic matched): not "
                     "up, or lost"};
  }
  std::uint64_t id = 0;
  {
    std::lock_guard lock(s.mutex);
    id = ++s.next_id;
    s.waited.insert(id);
  }
  // Written without the lock: a reader in this process may be served by this very thread.
  const bool written =
      write_text(s.request_writers[to], {{"id", id}, {"from", s.controllers[s.me]}, {"request", request}});
  std::unique_lock lock(s.mutex);
  if (!written) {
    s.waited.erase(id);
    return Error{ErrorCode::SYSTEM, "the request to controller " + name + " could not be written over DDS"};
  }
  const bool answered = s.changed.wait_for(lock, limit, [&] { return s.done.count(id) != 0; });
  s.waited.erase(id);
  if (!answered) {
    return Error{ErrorCode::TIMEOUT, "controller " + name + " did not answer over DDS within " +
                                         std::to_string(limit.count() / 1000) + " s: lost, or busy"};
  }
  json answer = std::move(s.done[id]);
  s.done.erase(id);
  return answer;
}

}  // namespace cellnet::ipc
