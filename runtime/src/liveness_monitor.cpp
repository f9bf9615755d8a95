#include "delta/runtime/liveness_monitor.hpp"

namespace delta::runtime {

LivenessMonitor::LivenessMonitor(Participant& p)
    : reader_(p, msg::topic::kComponentStatus, QosClass::kHeartbeat, ReaderOptions{0}) {}

void LivenessMonitor::Poll() {
  const Time now = clock_.Now();
  buf_.clear();
  reader_.Take(buf_, 1024);
  for (const auto& r : buf_) {
    auto& v = components_[r.value.name];
    v.last = r.value;
    v.received_at = now;
    v.stopped = r.value.state == delta_msg_COMP_STOPPING;
  }
  // Death is decided here, from the heartbeat period, not from Cyclone's instance states: with
  // AUTOMATIC liveliness 0.10.2 was seen to report a live writer NOT_ALIVE (and auto-dispose its
  // instances) shortly after start-up, which would read as a spurious component death.
  for (auto& [name, v] : components_) {
    v.alive = !v.stopped && (now - v.received_at) <= kHeartbeatLease;
  }
}

bool LivenessMonitor::IsAlive(const std::string& name) const {
  auto it = components_.find(name);
  return it != components_.end() && it->second.alive;
}

}  // namespace delta::runtime
