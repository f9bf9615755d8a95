#include "delta/runtime/liveness_monitor.hpp"

namespace delta::runtime {

LivenessMonitor::LivenessMonitor(Participant& p)
    : reader_(p, msg::topic::kComponentStatus, QosClass::kHeartbeat) {}

void LivenessMonitor::Poll() {
  constexpr size_t kBatch = 32;
  msg::ComponentStatus buf[kBatch];
  void* ptrs[kBatch];
  dds_sample_info_t infos[kBatch];
  for (;;) {
    for (size_t i = 0; i < kBatch; ++i) ptrs[i] = &buf[i];
    // Invalid samples (liveliness lost, writer gone) carry only the key: it is read back with
    // dds_instance_get_key so that the death of a component is attributed by name.
    dds_return_t n = CheckDds(dds_take(reader_.handle(), ptrs, infos, kBatch, kBatch), "taking heartbeats");
    for (dds_return_t i = 0; i < n; ++i) {
      std::string name;
      if (infos[i].valid_data) {
        name = buf[i].name;
      } else {
        msg::ComponentStatus key{};
        if (dds_instance_get_key(reader_.handle(), infos[i].instance_handle, &key) < 0) continue;
        name = key.name;
      }
      auto& v = components_[name];
      if (infos[i].valid_data) v.last = buf[i];
      v.alive = infos[i].instance_state == DDS_IST_ALIVE && !(infos[i].valid_data && buf[i].state == delta_msg_COMP_STOPPING);
    }
    if (static_cast<size_t>(n) < kBatch) break;
  }
}

bool LivenessMonitor::IsAlive(const std::string& name) const {
  auto it = components_.find(name);
  return it != components_.end() && it->second.alive;
}

}  // namespace delta::runtime
