#include "delta/runtime/participant.hpp"

#include <map>
#include <mutex>

#include <unistd.h>

#include "delta/runtime/error.hpp"
#include "delta/runtime/qos.hpp"

namespace delta::runtime {

Entity& Entity::operator=(Entity&& o) noexcept {
  if (this != &o) {
    if (e_ > 0) dds_delete(e_);
    e_ = o.e_;
    o.e_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  if (e_ > 0) dds_delete(e_);
}

std::string HostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown-host";
  return buf;
}

namespace {

// A Cyclone domain can be created once per process with an explicit configuration; every
// participant of the process on that domain shares it. The map is process-wide because the
// Cyclone domain is.
std::shared_ptr<void> AcquireDomain(const DdsConfig& c) {
  static std::mutex mu;
  static std::map<int, std::weak_ptr<void>> domains;
  std::lock_guard lock(mu);
  if (auto existing = domains[c.domain_id].lock()) return existing;
  dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(c.domain_id), c.xml.c_str());
  CheckDds(d, "creating DDS domain " + std::to_string(c.domain_id) + " with configuration from " + c.source);
  auto holder = std::shared_ptr<void>(reinterpret_cast<void*>(static_cast<intptr_t>(d)), [](void* p) {
    dds_delete(static_cast<dds_entity_t>(reinterpret_cast<intptr_t>(p)));
  });
  domains[c.domain_id] = holder;
  return holder;
}

}  // namespace

Participant::Participant(const DdsConfig& config, ParticipantIdentity id) : config_(config), id_(std::move(id)) {
  if (id_.host.empty()) id_.host = HostName();
  domain_ = AcquireDomain(config_);
  QosPtr qos(dds_create_qos());
  const std::string name = entity_name();
  dds_qset_entity_name(qos.get(), name.c_str());
  const std::string user = "name=" + id_.name + ";host=" + id_.host + ";pid=" + std::to_string(getpid());
  dds_qset_userdata(qos.get(), user.data(), user.size());
  participant_ =
      Entity(CheckDds(dds_create_participant(static_cast<dds_domainid_t>(config_.domain_id), qos.get(), nullptr),
                      "creating participant '" + name + "' on domain " + std::to_string(config_.domain_id)));
  auto part = PartitionQos(config_.partition);
  publisher_ = Entity(
      CheckDds(dds_create_publisher(participant_.get(), part.get(), nullptr), "creating publisher for '" + name + "'"));
  subscriber_ = Entity(CheckDds(dds_create_subscriber(participant_.get(), part.get(), nullptr),
                                "creating subscriber for '" + name + "'"));
}

Participant::~Participant() {
  subscriber_ = Entity();
  publisher_ = Entity();
  participant_ = Entity();
}

std::string Participant::entity_name() const { return id_.name + "@" + id_.host + ":" + std::to_string(getpid()); }

dds_entity_t Participant::Topic(const std::string& name, const dds_topic_descriptor_t* desc) {
  // dds_create_topic returns the existing topic when called again with the same type.
  return CheckDds(dds_create_topic(participant_.get(), desc, name.c_str(), nullptr, nullptr),
                  "creating topic '" + name + "'");
}

}  // namespace delta::runtime
