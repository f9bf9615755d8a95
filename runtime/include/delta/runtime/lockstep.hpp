#pragma once
// Lockstep protocol between the simulator (master) and executors in simulated-time mode.
//
//   0. Every lockstep participant counts what it writes per topic. Acks report an executor's
//      cumulative counts; SimClock{k} carries the sum over all executors (and the master's own
//      writes), i.e. everything written before step k. runs Executor::RunSimTime and subscribes to delta/sim/clock
//      (reliable). The master knows how many executors take part (expected_acks).
//   2. For step k the master first publishes the sensor data of time t_k, then SimClock{step=k,
//      time_ns=t_k}.
//   3. Each executor first waits until each of its inputs has received as many samples as
//      SimClock{k}.written says were written on that topic (kLockstepInputTimeout, then a warning
//      and ack.input_timeouts), then runs every activation due at or before t_k (periodic: n*period <= t_k;
//      trigger: once if trigger data is pending), with its clock set to the activation time,
//      writes its outputs, then publishes LockstepAck{executor, step=k} (reliable).
//   4. The master waits for an ack of step k from every executor, then takes the outputs
//      (actuator commands) and integrates to t_{k+1}.
// Inputs in simulated time only see samples stamped before the tick time (or written by the
// same executor), so the order in which processes finish a step never changes what a tick
// sees: a multi-process run is reproducible for a given seed.
#include <chrono>
#include <functional>
#include <map>
#include <string>

#include "delta/runtime/participant.hpp"
#include "delta/runtime/time.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::runtime {

// How long an executor waits for the data of a step before declaring the run broken.
inline constexpr std::chrono::milliseconds kLockstepInputTimeout{2000};

// Per-topic sample counts, as carried in SimClock and LockstepAck.
class TopicCounts {
 public:
  void Add(const std::string& topic, uint64_t n) { counts_[topic] += n; }
  void Set(const std::string& topic, uint64_t n) { counts_[topic] = n; }
  uint64_t Get(const std::string& topic) const {
    auto it = counts_.find(topic);
    return it == counts_.end() ? 0 : it->second;
  }
  // Throws std::length_error beyond MAX_LOCKSTEP_TOPICS topics.
  void ToMsg(delta_msg_TopicCount (&out)[delta_msg_MAX_LOCKSTEP_TOPICS], uint8_t& n) const;
  static TopicCounts FromMsg(const delta_msg_TopicCount (&in)[delta_msg_MAX_LOCKSTEP_TOPICS], uint8_t n);
  const std::map<std::string, uint64_t>& all() const { return counts_; }

 private:
  std::map<std::string, uint64_t> counts_;
};

class LockstepMaster {
 public:
  LockstepMaster(Participant& p, uint32_t expected_acks);
  // The master's own writes (e.g. sensor data of the simulator) that executors must wait for.
  void CountOwnWrite(const std::string& topic, uint64_t n = 1) { own_.Add(topic, n); }
  // Publishes step k at time t and blocks until all expected executors acknowledged it.
  // Throws std::runtime_error naming the executors seen so far when `timeout` (wall) expires;
  // returns false (step not complete) as soon as `cancelled` says so (shutdown while waiting).
  bool Step(Time t, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000), const std::function<bool()>& cancelled = {});
  // Waits until `expected_acks` clock readers are matched (executors started).
  bool WaitForExecutors(std::chrono::milliseconds timeout);
  uint64_t step() const { return step_; }
  // What the executors reported written up to their latest acks, per channel.
  TopicCounts Written() const;

 private:
  Writer<msg::SimClock> clock_;
  Reader<msg::LockstepAck> acks_;
  uint32_t expected_;
  uint64_t step_ = 0;
  dds_entity_t ws_ = 0;
  Entity ws_owner_;
  Entity cond_owner_;
  std::map<std::string, uint64_t> last_ack_;
  std::map<std::string, TopicCounts> written_;  // per executor, from its latest ack
  TopicCounts own_;
  std::vector<Received<msg::LockstepAck>> buf_;
};

}  // namespace delta::runtime
