#pragma once
// Watches component heartbeats (published every kHeartbeatPeriod): who is alive (a heartbeat
// within kHeartbeatLease and not STOPPING), their last reported state, and who died. Used by the supervisor, the
// launcher (readiness) and `delta component list`.
#include <map>
#include <string>
#include <vector>

#include "delta/runtime/time.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::runtime {

struct ComponentView {
  msg::ComponentStatus last{};
  Time received_at{};    // monitor clock
  bool stopped = false;  // announced its shutdown
  bool alive = false;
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
  SteadyClock clock_;
  std::vector<Received<msg::ComponentStatus>> buf_;
  std::map<std::string, ComponentView> components_;
};

}  // namespace delta::runtime
