#pragma once
// RAII DDS participant that names itself (component/process, host, pid) so that tools can list
// who is on the bus, and owns the publisher/subscriber carrying the configured partition.
#include <memory>
#include <string>

#include <dds/dds.h>

#include "delta/runtime/dds_config.hpp"

namespace delta::runtime {

// Owns one DDS entity and deletes it (and its children) on destruction.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  Entity(Entity&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  Entity& operator=(Entity&& o) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity();
  dds_entity_t get() const { return e_; }
  explicit operator bool() const { return e_ > 0; }

 private:
  dds_entity_t e_ = 0;
};

struct ParticipantIdentity {
  std::string name;  // process or tool name, e.g. "flight_core" or "delta-cli"
  std::string host;  // defaults to gethostname()
};

class Participant {
 public:
  Participant(const DdsConfig& config, ParticipantIdentity id);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_.get(); }
  dds_entity_t publisher() const { return publisher_.get(); }
  dds_entity_t subscriber() const { return subscriber_.get(); }
  const DdsConfig& config() const { return config_; }
  const ParticipantIdentity& identity() const { return id_; }
  // "name@host:pid", used as the DDS entity name.
  std::string entity_name() const;

  // Topic handle for (name, descriptor), created once per participant.
  dds_entity_t Topic(const std::string& name, const dds_topic_descriptor_t* desc);

 private:
  DdsConfig config_;
  ParticipantIdentity id_;
  std::shared_ptr<void> domain_;  // keeps the process-wide domain alive
  Entity participant_;
  Entity publisher_;
  Entity subscriber_;
};

std::string HostName();

}  // namespace delta::runtime
