// SPDX-License-Identifier: Apache-2.0
// A split cell's gate messages over Cyclone DDS's C API (issue 15): the same GateTransport as the shared-memory
// rings, so the controllers' supervisors do not know which one carries their gates.
#include "cellnet/ipc/dds_gate_transport.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cassert>
#include <iterator>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>
#include <utility>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "dds_domain.hpp"
#include "gate_message.h"

namespace cellnet::ipc {
namespace {

using detail::dds_error;

/// Samples taken per dds_take call; the listener takes until none is left.
constexpr std::uint32_t take_batch = 64;

/// The gate topics: every update must arrive, in its sender's order (reliable, keep-all), and an update is
/// only ever written to a receiver that is ready for it, so nothing is kept for late joiners (volatile).
dds_qos_t* gate_qos() {
  dds_qos_t* qos = dds_create_qos();
  // A full history refuses a write at once (no blocking in the engine thread); the update waits and is retried.
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  return qos;
}

/// The presence topics: one sample per controller that a late joiner must still see (transient-local,
/// keep-last 1), whose writer's liveliness (automatic, asserted by the participant) tells the others when the
/// controller is gone.
dds_qos_t* presence_qos(std::chrono::milliseconds lease) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(lease.count()));
  return qos;
}

/// A number for this run of a controller, another in each (0 stands for none).
std::uint64_t draw_run() {
  std::random_device device;
  std::uint64_t run = 0;
  while (run == 0) run = (std::uint64_t{device()} << 32) ^ device();
  return run;
}

}  // namespace

const std::string& dds_loopback_config() {
  // Unicast discovery on lo: each participant probes the ports of the participant indices on 127.0.0.1.
  static const std::string config = R"(<CycloneDDS><Domain Id="any">
  <General>
    <Interfaces><NetworkInterface name="lo"/></Interfaces>
    <AllowMulticast>false</AllowMulticast>
  </General>
  <Discovery>
    <ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
    <Peers><Peer Address="127.0.0.1"/></Peers>
  </Discovery>
</Domain></CycloneDDS>)";
  return config;
}

std::string dds_topic_name_part(std::string_view name) {
  std::string part;
  for (const char c : name) {
    if (c == '_') {
      part += "__";
    } else if (c == '-') {
      part += "_h";
    } else {
      part += c;
    }
  }
  return part;
}

std::string dds_gate_topic(std::string_view cell, std::string_view controller) {
  return detail::cell_topic(cell, "gates", controller);
}

std::string dds_alive_topic(std::string_view cell, std::string_view controller) {
  return detail::cell_topic(cell, "alive", controller);
}

struct DdsGateTransport::Entities {
  detail::DdsParticipant participant;
  dds_entity_t gate_reader = 0;
  std::vector<dds_entity_t> gate_writers;     ///< per controller (0 for this one)
  dds_entity_t presence_writer = 0;
  std::vector<dds_entity_t> presence_readers;  ///< per controller (0 for this one)
  std::function<void()> wake;
  /// What the listeners need to find their way back: the transport and, for a presence reader, the peer.
  struct Cookie {
    DdsGateTransport* transport;
    std::size_t peer;
  };
  std::vector<std::unique_ptr<Cookie>> cookies;
};

/// The C callbacks of the DDS listeners (on a DDS thread).
struct DdsCallbacks {
  static void data_available(dds_entity_t, void* arg) {
    static_cast<DdsGateTransport::Entities::Cookie*>(arg)->transport->on_data();
  }
  static void liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
    const auto* cookie = static_cast<DdsGateTransport::Entities::Cookie*>(arg);
    if (status.not_alive_count_change > 0) {
      cookie->transport->on_liveliness(cookie->peer, static_cast<std::uint32_t>(status.not_alive_count_change));
    }
  }
};

DdsGateTransport::DdsGateTransport(std::string cell, std::vector<std::string> controllers, std::size_t me)
    : cell_(std::move(cell)),
      controllers_(std::move(controllers)),
      me_(me),
      dds_(std::make_unique<Entities>()),
      ready_(controllers_.size(), false),
      was_lost_(controllers_.size(), false),
      presence_writer_(controllers_.size(), 0),
      presence_stamp_(controllers_.size(), 0),
      stale_readers_(controllers_.size()),
      run_(draw_run()),
      peer_run_(controllers_.size(), 0),
      sent_to_(controllers_.size(), 0),
      from_(controllers_.size()) {}

DdsGateTransport::~DdsGateTransport() {
  // First, while what the listeners use is still there: waits for listeners that are running.
  dds_->participant.close();
}

Result<std::unique_ptr<DdsGateTransport>> DdsGateTransport::open(std::string_view cell,
                                                                 std::vector<std::string> controllers,
                                                                 std::size_t me, const DdsSettings& settings,
                                                                 std::function<void()> wake) {
  assert(me < controllers.size());
  std::unique_ptr<DdsGateTransport> sut(new DdsGateTransport(std::string(cell), std::move(controllers), me));
  Entities& dds = *sut->dds_;
  dds.wake = std::move(wake);
  if (auto joined = dds.participant.open(settings); !joined) return joined.error();
  const auto& names = sut->controllers_;
  auto cookie = [&](std::size_t peer) {
    dds.cookies.push_back(std::make_unique<Entities::Cookie>(Entities::Cookie{sut.get(), peer}));
    return dds.cookies.back().get();
  };

  dds_qos_t* gates = gate_qos();
  dds_qos_t* presence = presence_qos(settings.lease);
  auto made = [&]() -> Result<bool> {
    dds.gate_writers.assign(names.size(), 0);
    dds.presence_readers.assign(names.size(), 0);
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string gate_topic = dds_gate_topic(sut->cell_, names[c]);
      const std::string alive_topic = dds_alive_topic(sut->cell_, names[c]);
      if (c == me) {
        dds_listener_t* on_data = dds_create_listener(cookie(c));
        dds_lset_data_available(on_data, DdsCallbacks::data_available);
        auto reader = dds.participant.endpoint(false, cellnet_dds_GateMessage_desc, gate_topic, gates, on_data);
        dds_delete_listener(on_data);
        if (!reader) return reader.error();
        dds.gate_reader = reader.value();
        auto writer = dds.participant.endpoint(true, cellnet_dds_Presence_desc, alive_topic, presence, nullptr);
        if (!writer) return writer.error();
        dds.presence_writer = writer.value();
        const cellnet_dds_Presence hello{false, sut->run_};
        if (const auto rc = dds_write(dds.presence_writer, &hello); rc < 0) return dds_error("DDS presence", rc);
        continue;
      }
      auto writer = dds.participant.endpoint(true, cellnet_dds_GateMessage_desc, gate_topic, gates, nullptr);
      if (!writer) return writer.error();
      dds.gate_writers[c] = writer.value();
      dds_listener_t* on_lost = dds_create_listener(cookie(c));
      dds_lset_liveliness_changed(on_lost, DdsCallbacks::liveliness_changed);
      auto reader = dds.participant.endpoint(false, cellnet_dds_Presence_desc, alive_topic, presence, on_lost);
      dds_delete_listener(on_lost);
      if (!reader) return reader.error();
      dds.presence_readers[c] = reader.value();
    }
    return true;
  }();
  dds_delete_qos(gates);
  dds_delete_qos(presence);
  if (!made) return made.error();
  // The data that came before the listener was set is taken now.
  sut->on_data();
  return sut;
}

Result<std::unique_ptr<DdsGateTransport>> DdsGateTransport::open_for_part(std::string_view cell,
                                                                          std::vector<std::string> controllers,
                                                                          std::size_t me,
                                                                          const DdsSettings& settings) {
  auto segment = CellSegment::attach(segment_name(cell, controllers[me]));
  if (!segment) return segment.error();
  auto own = std::make_shared<CellSegment>(std::move(segment.value()));
  return open(cell, std::move(controllers), me, settings, [own] { own->layout().engine_doorbell.ring(); });
}

bool DdsGateTransport::ready(std::size_t to) {
  if (ready_[to]) return true;
  dds_publication_matched_status_t matched{};
  if (dds_get_publication_matched_status(dds_->gate_writers[to], &matched) < 0 || matched.current_count == 0) {
    return false;
  }
  cellnet_dds_Presence presence{};
  void* samples[1] = {&presence};
  dds_sample_info_t info{};
  dds_return_t n = dds_read(dds_->presence_readers[to], samples, &info, 1, 1);
  // A writer gone (its proxy dropped in a cut) leaves a sample without data at the head, which would hide the
  // `ready` its writer sends when it is back: it is taken away (bounded: a keep-last 1 reader holds few).
  for (int i = 0; i < 4 && n > 0 && !info.valid_data; ++i) {
    (void)dds_take(dds_->presence_readers[to], samples, &info, 1, 1);
    n = dds_read(dds_->presence_readers[to], samples, &info, 1, 1);
  }
  if (n <= 0 || !info.valid_data || !presence.ready) return false;
  if (was_lost_[to]) {
    // A restarted controller (another presence writer) must have its new gate reader matched by our writer, or
    // what we write goes only to the reader of its run that died.
    const auto stale = stale_readers_[to];
    const auto now = matched_readers(to);
    const bool new_reader = std::any_of(now.begin(), now.end(), [&](std::uint64_t r) {
      return std::find(stale.begin(), stale.end(), r) == stale.end();
    });
    if (info.publication_handle != presence_writer_[to] && !new_reader) return false;
    was_lost_[to] = false;
    rejoined_.push_back(to);
  }
  presence_writer_[to] = info.publication_handle;
  presence_stamp_[to] = info.source_timestamp;
  if (presence.run != peer_run_[to]) {
    // Another run of it (restarted): what went to the one before is no more in flight, it died with it.
    peer_run_[to] = presence.run;
    sent_to_[to] = 0;
  }
  ready_[to] = true;
  return true;
}

std::vector<std::uint64_t> DdsGateTransport::matched_readers(std::size_t to) const {
  dds_instance_handle_t handles[max_controllers * 4];
  const dds_return_t n = dds_get_matched_subscriptions(dds_->gate_writers[to], handles, std::size(handles));
  std::vector<std::uint64_t> out;
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(std::size(handles)); ++i) out.push_back(handles[i]);
  return out;
}

void DdsGateTransport::forget_lost(std::size_t peer) {
  // Its last `ready` is of the run that was lost: a controller back (restarted, or reachable again after a cut)
  // says ready anew, and only then are its gates written again, all of them (take_rejoined).
  ready_[peer] = false;
  was_lost_[peer] = true;
  stale_readers_[peer] = matched_readers(peer);
  // Keep-last 1 holds one sample: the lost run's is dropped; a new run's (restarted before its old one's lease
  // ran out) stays for ready() to find, and so does a newer `ready` of the same run (cut off, it noticed us
  // lost and said ready anew, which reached us after the cut but before our own lease of it ran out).
  cellnet_dds_Presence presence{};
  void* samples[1] = {&presence};
  dds_sample_info_t info{};
  if (dds_read(dds_->presence_readers[peer], samples, &info, 1, 1) <= 0) return;
  if (presence_writer_[peer] == 0 && info.valid_data) {
    // Never written to, so never taken as ready: what it said last is of the run that was lost.
    presence_writer_[peer] = info.publication_handle;
    presence_stamp_[peer] = info.source_timestamp;
  }
  if (info.publication_handle == presence_writer_[peer] && info.source_timestamp <= presence_stamp_[peer]) {
    (void)dds_take(dds_->presence_readers[peer], samples, &info, 1, 1);
  }
}

void DdsGateTransport::announce_when_ready() {
  if (announced_) return;
  // Ready once our gate reader matched a writer of every other controller: what they write after they read
  // this reaches us.
  dds_subscription_matched_status_t matched{};
  if (dds_get_subscription_matched_status(dds_->gate_reader, &matched) < 0) return;
  if (matched.current_count + 1 < controllers_.size()) return;
  const cellnet_dds_Presence presence{true, run_};
  announced_ = dds_write(dds_->presence_writer, &presence) >= 0;
}

bool DdsGateTransport::write(std::size_t to, const GateUpdate& update) {
  if (!ready(to)) return false;
  const cellnet_dds_GateMessage message{update.link, update.value, static_cast<std::uint32_t>(me_), run_,
                                        peer_run_[to]};
  if (dds_write(dds_->gate_writers[to], &message) < 0) return false;
  ++sent_to_[to];
  return true;
}

void DdsGateTransport::send(std::size_t to, const GateUpdate& update) {
  assert(to < controllers_.size() && to != me_);
  // Behind a waiting update, this one waits too: a gate's values arrive in order.
  if (!waiting_.empty() || !write(to, update)) waiting_.emplace_back(to, update);
}

bool DdsGateTransport::flush() {
  announce_when_ready();
  // A lost controller is looked for on every pass, not only when an update waits for it: once back it is sent
  // every gate again (take_rejoined), whether or not one changed meanwhile.
  for (std::size_t c = 0; c < controllers_.size(); ++c) {
    if (was_lost_[c]) (void)ready(c);
  }
  while (!waiting_.empty() && write(waiting_.front().first, waiting_.front().second)) waiting_.pop_front();
  return waiting_.empty() && announced_;
}

void DdsGateTransport::on_data() {
  cellnet_dds_GateMessage messages[take_batch];
  void* samples[take_batch];
  dds_sample_info_t infos[take_batch];
  for (std::uint32_t i = 0; i < take_batch; ++i) samples[i] = &messages[i];
  bool any = false;
  for (;;) {
    const dds_return_t n = dds_take(dds_->gate_reader, samples, infos, take_batch, take_batch);
    if (n <= 0) break;
    std::lock_guard lock(inbox_mutex_);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      inbox_.push_back({{messages[i].link, messages[i].value}, messages[i].from, messages[i].from_run,
                        messages[i].to_run});
      any = true;
    }
    inbox_size_.store(inbox_.size(), std::memory_order_release);
  }
  if (any && dds_->wake) dds_->wake();
}

void DdsGateTransport::on_liveliness(std::size_t peer, std::uint32_t) {
  {
    std::lock_guard lock(inbox_mutex_);
    lost_.push_back(controllers_[peer]);
  }
  if (dds_->wake) dds_->wake();
}

std::vector<std::string> DdsGateTransport::take_lost() {
  std::vector<std::string> lost;
  {
    std::lock_guard lock(inbox_mutex_);
    lost = std::exchange(lost_, {});
  }
  for (const auto& name : lost) {
    const auto peer = static_cast<std::size_t>(std::find(controllers_.begin(), controllers_.end(), name) -
                                               controllers_.begin());
    if (peer < controllers_.size() && peer != me_) forget_lost(peer);
  }
  // We say ready again too: the one that was lost takes a new `ready` from us as its sign that we are back.
  if (!lost.empty()) announced_ = false;
  return lost;
}

std::vector<std::size_t> DdsGateTransport::take_rejoined() { return std::exchange(rejoined_, {}); }

bool DdsGateTransport::receive(GateUpdate& update) {
  Inbound in;
  {
    std::lock_guard lock(inbox_mutex_);
    if (inbox_.empty()) return false;
    in = inbox_.front();
    inbox_.pop_front();
    inbox_size_.store(inbox_.size(), std::memory_order_release);
  }
  update = in.update;
  count_received(in);
  return true;
}

void DdsGateTransport::count_received(const Inbound& in) {
  // Written for a run of ours before this one (we were restarted): its sender counts it no more once it has
  // our new `ready`. It is applied all the same: a gate message carries a value.
  if (in.to_run != run_ || in.from >= from_.size() || in.from == me_) return;
  SenderRun& sender = from_[in.from];
  if (in.from_run != sender.run) {
    if (std::find(sender.retired.begin(), sender.retired.end(), in.from_run) != sender.retired.end()) return;
    // Its new run: what its run before sent went with the counts of that run.
    if (sender.run != 0) sender.retired.push_back(sender.run);
    sender.run = in.from_run;
    sender.received = 0;
  }
  ++sender.received;
}

std::uint64_t DdsGateTransport::sent() const { return std::accumulate(sent_to_.begin(), sent_to_.end(), std::uint64_t{0}); }

std::uint64_t DdsGateTransport::received() const {
  std::uint64_t sum = 0;
  for (const auto& sender : from_) sum += sender.received;
  return sum;
}

bool DdsGateTransport::pending() const { return inbox_size_.load(std::memory_order_acquire) > 0; }

}  // namespace cellnet::ipc
