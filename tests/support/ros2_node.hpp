// SPDX-License-Identifier: Apache-2.0
#pragma once
// A stand-in for a ROS 2 node on Cyclone DDS (ROS 2 itself is not installable here), made as rmw_cyclonedds
// makes its endpoints: ROS type names, types registered without XTypes type information (matched by name
// alone), XCDR1 only, ROS 2's default QoS (reliable, volatile, keep-last 10). Its readers keep what arrived.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cellnet/ipc/dds_gate_transport.hpp"
#include "std_msgs.h"

namespace cellnet::test {

class Ros2Node {
 public:
  /// A participant in `domain`, on the project's loopback-only configuration (nothing leaves the machine).
  explicit Ros2Node(std::uint32_t domain) {
    domain_ = dds_create_domain(domain, ipc::dds_loopback_config().c_str());
    participant_ = dds_create_participant(domain, nullptr, nullptr);
  }
  ~Ros2Node() {
    if (participant_ > 0) dds_delete(participant_);
    if (domain_ > 0) dds_delete(domain_);
  }
  Ros2Node(const Ros2Node&) = delete;
  Ros2Node& operator=(const Ros2Node&) = delete;

  [[nodiscard]] bool ok() const { return participant_ > 0; }

  /// Subscribes to `topic` (a DDS name, `rt/...`) of std_msgs/msg/Bool or std_msgs/msg/String; a
  /// `transient_local` one (as `ros2 topic echo` picks for transient-local publishers) gets the last value too.
  void subscribe_bool(const std::string& topic, bool transient_local = false) {
    readers_[topic] = endpoint(false, bool_type(), topic, transient_local);
  }
  void subscribe_string(const std::string& topic) { readers_[topic] = endpoint(false, string_type(), topic); }
  /// A std_msgs/msg/String publisher on `topic`.
  void advertise_string(const std::string& topic) { writers_[topic] = endpoint(true, string_type(), topic); }

  /// True once `topic`'s endpoint matched `at_least` endpoints on the other side (a signal that every controller
  /// of a split cell reads must wait for all of them: a volatile write reaches only the readers matched then).
  bool matched(const std::string& topic, std::uint32_t at_least = 1) {
    if (auto w = writers_.find(topic); w != writers_.end()) {
      dds_publication_matched_status_t status{};
      return dds_get_publication_matched_status(w->second, &status) >= 0 && status.current_count >= at_least;
    }
    dds_subscription_matched_status_t status{};
    return dds_get_subscription_matched_status(readers_.at(topic), &status) >= 0 &&
           status.current_count >= at_least;
  }

  void publish(const std::string& topic, const std::string& text) {
    const std_msgs_msg_dds__String_ message{const_cast<char*>(text.c_str())};
    (void)dds_write(writers_.at(topic), &message);
  }

  /// Every Bool value that came on `topic` so far (taken, and kept here).
  const std::vector<bool>& bools(const std::string& topic) {
    std_msgs_msg_dds__Bool_ message{};
    void* samples[1] = {&message};
    dds_sample_info_t info{};
    while (dds_take(readers_.at(topic), samples, &info, 1, 1) > 0) {
      if (info.valid_data) bools_[topic].push_back(message.data);
    }
    return bools_[topic];
  }

  /// Every String that came on `topic` so far, each on a line of its own.
  const std::string& strings(const std::string& topic) {
    for (;;) {
      void* samples[1] = {nullptr};  // Cyclone lends the sample
      dds_sample_info_t info{};
      if (dds_take(readers_.at(topic), samples, &info, 1, 1) <= 0) break;
      const auto* message = static_cast<const std_msgs_msg_dds__String_*>(samples[0]);
      if (info.valid_data && message->data != nullptr) strings_[topic] += std::string(message->data) + "\n";
      dds_return_loan(readers_.at(topic), samples, 1);
    }
    return strings_[topic];
  }

 private:
  static dds_topic_descriptor_t without_type_information(const dds_topic_descriptor_t& t) {
    return {t.m_size, t.m_align, t.m_flagset & ~static_cast<std::uint32_t>(DDS_TOPIC_XTYPES_METADATA), t.m_nkeys,
            t.m_typename, t.m_keys, t.m_nops, t.m_ops, t.m_meta, {nullptr, 0}, {nullptr, 0},
            t.restrict_data_representation};
  }
  static const dds_topic_descriptor_t& bool_type() {
    static const dds_topic_descriptor_t type = without_type_information(std_msgs_msg_dds__Bool__desc);
    return type;
  }
  static const dds_topic_descriptor_t& string_type() {
    static const dds_topic_descriptor_t type = without_type_information(std_msgs_msg_dds__String__desc);
    return type;
  }

  dds_entity_t endpoint(bool writer, const dds_topic_descriptor_t& type, const std::string& name,
                        bool transient_local = false) {
    const dds_entity_t topic = dds_create_topic(participant_, &type, name.c_str(), nullptr, nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
    dds_qset_durability(qos, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
    dds_qset_data_representation(qos, 1, xcdr1);
    const dds_entity_t e =
        writer ? dds_create_writer(participant_, topic, qos, nullptr) : dds_create_reader(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
    return e;
  }

  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  std::map<std::string, dds_entity_t> readers_;
  std::map<std::string, dds_entity_t> writers_;
  std::map<std::string, std::vector<bool>> bools_;
  std::map<std::string, std::string> strings_;
};

}  // namespace cellnet::test
