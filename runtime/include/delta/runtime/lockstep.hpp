#pragma once
// Lockstep protocol between the simulator (master) and executors in simulated-time mode.
//
//   1. Every participating executor runs Executor::RunSimTime and subscribes to delta/sim/clock
//      (reliable). The master knows how many executors take part (expected_acks).
//   2. For step k the master first publishes the sensor data of time t_k, then SimClock{step=k,
//      time_ns=t_k}.
//   3. Each executor runs every activation due at or before t_k (periodic: n*period <= t_k;
//      trigger: once if trigger data is pending), with its clock set to the activation time,
//      writes its outputs, then publishes LockstepAck{executor, step=k} (reliable).
//   4. The master waits for an ack of step k from every executor, then takes the outputs
//      (actuator commands) and integrates to t_{k+1}.
// Inputs in simulated time only see samples stamped before the tick time (or written by the
// same executor), so the order in which processes finish a step never changes what a tick
// sees: a multi-process run is reproducible for a given seed.
#include <chrono>
#include <map>
#include <string>

#include "delta/runtime/participant.hpp"
#include "delta/runtime/time.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::runtime {

class LockstepMaster {
 public:
  LockstepMaster(Participant& p, uint32_t expected_acks);
  // Publishes step k at time t and blocks until all expected executors acknowledged it.
  // Throws std::runtime_error naming the executors seen so far when `timeout` (wall) expires.
  void Step(Time t, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
  // Waits until `expected_acks` clock readers are matched (executors started).
  bool WaitForExecutors(std::chrono::milliseconds timeout);
  uint64_t step() const { return step_; }

 private:
  Writer<msg::SimClock> clock_;
  Reader<msg::LockstepAck> acks_;
  uint32_t expected_;
  uint64_t step_ = 0;
  dds_entity_t ws_ = 0;
  Entity ws_owner_;
  Entity cond_owner_;
  std::map<std::string, uint64_t> last_ack_;
  std::vector<Received<msg::LockstepAck>> buf_;
};

}  // namespace delta::runtime
