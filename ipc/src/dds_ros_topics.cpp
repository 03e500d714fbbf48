// SPDX-License-Identifier: Apache-2.0
// A cell's ROS 2 topics over Cyclone DDS's C API, made as ROS 2's Cyclone RMW (rmw_cyclonedds) makes its own:
// topic `rt/` + the ROS name, type `PKG::msg::dds_::TYPE_`, XCDR1, no XTypes type information.
#include "cellnet/ipc/dds_ros_topics.hpp"

#include <dds/dds.h>

#include <cassert>
#include <map>
#include <utility>

#include "dds_domain.hpp"
#include "std_msgs.h"

namespace cellnet::ipc {
namespace {

using detail::dds_error;

/// Signals taken per dds_take call; the listener takes until none is left.
constexpr std::uint32_t take_batch = 16;
/// ROS 2's default history depth (rmw_qos_profile_default).
constexpr std::int32_t ros_default_depth = 10;

/// `type` as the RMW registers it: without the XTypes type information idlc adds, so a reader or writer of ROS 2
/// (which has none) matches it by type name alone.
dds_topic_descriptor_t without_type_information(const dds_topic_descriptor_t& type) {
  return dds_topic_descriptor_t{type.m_size,
                                type.m_align,
                                type.m_flagset & ~static_cast<std::uint32_t>(DDS_TOPIC_XTYPES_METADATA),
                                type.m_nkeys,
                                type.m_typename,
                                type.m_keys,
                                type.m_nops,
                                type.m_ops,
                                type.m_meta,
                                {nullptr, 0},
                                {nullptr, 0},
                                type.restrict_data_representation};
}

const dds_topic_descriptor_t& ros_bool_descriptor() {
  static const dds_topic_descriptor_t type = without_type_information(std_msgs_msg_dds__Bool__desc);
  return type;
}

const dds_topic_descriptor_t& ros_string_descriptor() {
  static const dds_topic_descriptor_t type = without_type_information(std_msgs_msg_dds__String__desc);
  return type;
}

/// Reliable and XCDR1 only, as every ROS 2 endpoint over Cyclone; `transient_local` keeps the last sample for
/// a reader that comes later (a ROS 2 reader of its default volatile QoS still matches it).
dds_qos_t* ros_qos(bool transient_local, std::int32_t depth) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(qos, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(qos, 1, xcdr1);
  return qos;
}

}  // namespace

struct DdsRosTopics::Entities {
  detail::DdsParticipant participant;
  std::vector<dds_entity_t> marking;  ///< per place
  dds_entity_t alarms = 0;
  dds_entity_t firings = 0;
  dds_entity_t signal = 0;
  std::function<void()> wake;
};

/// The C callback of the signal reader's listener (on a DDS thread).
struct RosCallbacks {
  static void data_available(dds_entity_t, void* arg) { static_cast<DdsRosTopics*>(arg)->on_signal(); }
};

DdsRosTopics::DdsRosTopics() : dds_(std::make_unique<Entities>()) {}

DdsRosTopics::~DdsRosTopics() {
  // First, while what the signal listener uses is still there: waits for a listener that is running.
  dds_->participant.close();
}

Result<std::unique_ptr<DdsRosTopics>> DdsRosTopics::open(std::string_view cell, const std::vector<std::string>& places,
                                                   const DdsSettings& settings, std::function<void()> wake) {
  std::map<std::string, std::string> by_topic;
  for (const auto& p : places) {
    const auto [at, fresh] = by_topic.emplace(ros_marking_topic(cell, p), p);
    if (!fresh) {
      return Error{ErrorCode::INVALID_ARGUMENT, "places '" + at->second + "' and '" + p +
                                                    "' give one ROS 2 topic name, " + at->first +
                                                    " (ROS names allow letters, digits and single '_'): rename one"};
    }
  }
  std::unique_ptr<DdsRosTopics> sut(new DdsRosTopics());
  Entities& dds = *sut->dds_;
  dds.wake = std::move(wake);
  if (auto joined = dds.participant.open(settings); !joined) return joined.error();
  dds_qos_t* marking = ros_qos(true, 1);
  dds_qos_t* events = ros_qos(false, ros_default_depth);
  dds_listener_t* on_signal = dds_create_listener(sut.get());
  dds_lset_data_available(on_signal, RosCallbacks::data_available);
  auto made = [&]() -> Result<bool> {
    for (const auto& p : places) {
      auto w = dds.participant.endpoint(true, ros_bool_descriptor(), ros_marking_topic(cell, p), marking, nullptr);
      if (!w) return w.error();
      dds.marking.push_back(w.value());
    }
    auto alarms = dds.participant.endpoint(true, ros_string_descriptor(), ros_alarms_topic(cell), events, nullptr);
    if (!alarms) return alarms.error();
    dds.alarms = alarms.value();
    auto firings = dds.participant.endpoint(true, ros_string_descriptor(), ros_firings_topic(cell), events, nullptr);
    if (!firings) return firings.error();
    dds.firings = firings.value();
    auto signal = dds.participant.endpoint(false, ros_string_descriptor(), ros_signal_topic(cell), events, on_signal);
    if (!signal) return signal.error();
    dds.signal = signal.value();
    return true;
  }();
  dds_delete_listener(on_signal);
  dds_delete_qos(marking);
  dds_delete_qos(events);
  if (!made) return made.error();
  sut->on_signal();  // what came before the listener was set
  return sut;
}

bool DdsRosTopics::publish_marking(std::size_t place, bool marked) {
  assert(place < dds_->marking.size());
  const std_msgs_msg_dds__Bool_ message{marked};
  return dds_write(dds_->marking[place], &message) >= 0;
}

bool DdsRosTopics::publish_alarm(const std::string& line) {
  const std_msgs_msg_dds__String_ message{const_cast<char*>(line.c_str())};  // dds_write only reads it
  return dds_write(dds_->alarms, &message) >= 0;
}

bool DdsRosTopics::publish_firing(const std::string& line) {
  const std_msgs_msg_dds__String_ message{const_cast<char*>(line.c_str())};  // dds_write only reads it
  return dds_write(dds_->firings, &message) >= 0;
}

void DdsRosTopics::on_signal() {
  if (dds_->signal <= 0) return;
  bool any = false;
  for (;;) {
    void* samples[take_batch] = {};  // null: Cyclone lends its own samples
    dds_sample_info_t infos[take_batch];
    const dds_return_t n = dds_take(dds_->signal, samples, infos, take_batch, take_batch);
    if (n <= 0) break;
    {
      std::lock_guard lock(inbox_mutex_);
      for (dds_return_t i = 0; i < n; ++i) {
        const auto* message = static_cast<const std_msgs_msg_dds__String_*>(samples[i]);
        if (!infos[i].valid_data || message->data == nullptr) continue;
        inbox_.emplace_back(message->data);
        any = true;
      }
      inbox_size_.store(inbox_.size(), std::memory_order_release);
    }
    dds_return_loan(dds_->signal, samples, n);
  }
  if (any && dds_->wake) dds_->wake();
}

bool DdsRosTopics::take_signal(std::string& text) {
  std::lock_guard lock(inbox_mutex_);
  if (inbox_.empty()) return false;
  text = std::move(inbox_.front());
  inbox_.pop_front();
  inbox_size_.store(inbox_.size(), std::memory_order_release);
  return true;
}

}  // namespace cellnet::ipc
