// SPDX-License-Identifier: Apache-2.0
// The process's DDS domains, one per domain id, each made once with its configuration, and participants in them.
#include "dds_domain.hpp"

#include <cassert>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

namespace cellnet::ipc::detail {
namespace {

/// The configuration text for dds_create_domain: the named file's contents, else the loopback-only one.
Result<std::string> config_text(const DdsSettings& settings) {
  if (settings.config_file.empty()) return dds_loopback_config();
  std::ifstream in(settings.config_file);
  if (!in) return Error{ErrorCode::INVALID_ARGUMENT, "cannot read the DDS configuration " + settings.config_file};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A domain this process made, and how many users it has.
struct ProcessDomain {
  dds_entity_t entity = 0;
  std::size_t users = 0;
};

struct ProcessDomains {
  std::mutex mutex;
  std::map<std::uint32_t, ProcessDomain> by_id;
};

ProcessDomains& process_domains() {
  static ProcessDomains domains;
  return domains;
}

/// Creates domain `settings.domain` with its configuration unless this process made it; one more user of it.
Result<bool> join_dds_domain(const DdsSettings& settings) {
  auto text = config_text(settings);
  if (!text) return text.error();
  ProcessDomains& domains = process_domains();
  std::lock_guard lock(domains.mutex);
  ProcessDomain& shared = domains.by_id[settings.domain];
  if (shared.users == 0) {
    const dds_entity_t domain = dds_create_domain(settings.domain, text.value().c_str());
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      return dds_error("DDS domain " + std::to_string(settings.domain) +
                           (settings.config_file.empty() ? "" : " (configuration " + settings.config_file + ")"),
                       domain);
    }
    shared.entity = domain > 0 ? domain : 0;
  }
  ++shared.users;
  return true;
}

/// One user of `domain` less; the last one deletes it.
void leave_dds_domain(std::uint32_t domain) {
  ProcessDomains& domains = process_domains();
  std::lock_guard lock(domains.mutex);
  ProcessDomain& shared = domains.by_id[domain];
  if (--shared.users == 0 && shared.entity > 0) {
    dds_delete(shared.entity);
    shared.entity = 0;
  }
}

}  // namespace

Error dds_error(const std::string& what, dds_return_t rc) {
  return Error{ErrorCode::SYSTEM, what + ": " + dds_strretcode(rc)};
}

std::string cell_topic(std::string_view cell, std::string_view kind, std::string_view controller) {
  return "cellnet/" + dds_topic_name_part(cell) + "/" + std::string(kind) + "/" + dds_topic_name_part(controller);
}

Result<dds_entity_t> DdsParticipant::endpoint(bool writer, const dds_topic_descriptor_t& type,
                                              const std::string& name, const dds_qos_t* qos,
                                              const dds_listener_t* listener) const {
  const dds_entity_t topic = dds_create_topic(participant_, &type, name.c_str(), nullptr, nullptr);
  if (topic < 0) return dds_error("DDS topic " + name, topic);
  const dds_entity_t e = writer ? dds_create_writer(participant_, topic, qos, nullptr)
                                : dds_create_reader(participant_, topic, qos, listener);
  if (e < 0) return dds_error(std::string(writer ? "DDS writer of " : "DDS reader of ") + name, e);
  return e;
}

Result<bool> DdsParticipant::open(const DdsSettings& settings) {
  assert(!joined_ && "a participant opens once");
  if (auto domain = join_dds_domain(settings); !domain) return domain.error();
  joined_ = true;
  domain_ = settings.domain;
  participant_ = dds_create_participant(settings.domain, nullptr, nullptr);
  if (participant_ < 0) return dds_error("DDS participant", participant_);
  return true;
}

void DdsParticipant::close() noexcept {
  if (participant_ > 0) dds_delete(participant_);
  participant_ = 0;
  if (joined_) leave_dds_domain(domain_);
  joined_ = false;
}

}  // namespace cellnet::ipc::detail
