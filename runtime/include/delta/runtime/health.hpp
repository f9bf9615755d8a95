#pragma once
// Health of one component instance, written by its executor and read by the heartbeat thread.
#include <cstdint>
#include <mutex>
#include <string>

#include "delta/msg/messages.hpp"

namespace delta::runtime {

class ComponentHealth {
 public:
  struct Snapshot {
    delta_msg_ComponentState state = delta_msg_COMP_STARTING;
    std::string message;
    uint64_t ticks = 0;
    uint64_t errors = 0;
  };
  void Set(delta_msg_ComponentState s, std::string_view message) {
    std::lock_guard l(mu_);
    s_.state = s;
    if (s_.message != message) s_.message.assign(message);
  }
  void CountTick() {
    std::lock_guard l(mu_);
    ++s_.ticks;
  }
  void CountError() {
    std::lock_guard l(mu_);
    ++s_.errors;
  }
  Snapshot Get() const {
    std::lock_guard l(mu_);
    return s_;
  }

 private:
  mutable std::mutex mu_;
  Snapshot s_;
};

}  // namespace delta::runtime
