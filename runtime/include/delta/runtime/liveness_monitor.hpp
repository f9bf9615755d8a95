#pragma once
// Watches component heartbeats: who is alive (liveliness AUTOMATIC, lease kHeartbeatLease),
// their last reported state, and who died. Used by the supervisor, the launcher (readiness)
// and `delta component list`.
#include <map>
#include <string>
#include <vector>

#include "delta/runtime/time.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::runtime {

struct ComponentView {
  msg::ComponentStatus last{};
  bool alive = false;   // false after the writer's liveliness was lost or it disposed/unregistered
};

class LivenessMonitor {
 public:
  explicit LivenessMonitor(Participant& p);
  // Reads new samples and instance-state changes; call periodically.
  void Poll();
  const std::map<std::string, ComponentView>& components() const { return components_; }
  bool IsAlive(const std::string& name) const;
  dds_entity_t reader_handle() const { return reader_.handle(); }

 private:
  Reader<msg::ComponentStatus> reader_;
  std::map<std::string, ComponentView> components_;
};

}  // namespace delta::runtime
