#pragma once
// Lockstep protocol between the simulator (master) and executors in simulated-time mode.
//
//   0. Every lockstep participant counts what it writes per topic. Acks report an executor's
//      cumulative counts; SimClock{k} carries the sum over all executors (and the master's own
//      writes), i.e. everything written before step k.
//   1. Each executor runs Executor::RunSimTime and subscribes to delta/sim/clock and to its own
//      LockstepClockTopic(executor) (both reliable). The master knows how many executors take
//      part (expected_acks).
//   2. For step k the master first publishes the sensor data of time t_k, then SimClock{step=k,
//      time_ns=t_k} to the executors that have work in step k (below).
//   3. Each executor first waits until each of its inputs has received as many samples as
//      SimClock{k}.written says were written on that topic (kLockstepInputTimeout, then a warning
//      and ack.input_timeouts), then runs every activation due at or before t_k (periodic: n*period <= t_k;
//      trigger: once if trigger data is pending), with its clock set to the activation time,
//      writes its outputs, then publishes LockstepAck{executor, step=k} (reliable), which also
//      says when it next has work: its next periodic activation (next_due_ns) and the sample
//      count of its trigger topic at which it may trigger (wake_topic, wake_at_count).
//   4. The master waits for an ack of step k from every executor it sent step k to, then takes
//      the outputs (actuator commands) and integrates to t_{k+1}.
// Targeting: until every executor has acknowledged once and its own clock topic is matched, all
// steps go to all executors on delta/sim/clock. Then step k goes only to the executors whose
// next_due_ns <= t_k or whose wake topic has reached wake_at_count (counting samples that are
// still hidden at t_k, so an executor is sent a step too many rather than one too few); a step
// with none is pure physics. An executor left out would have run no activation in that step, and
// its inputs keep what arrives meanwhile (reader history deep enough for the longest gap), so the
// outputs are those of the run in which every executor processes every step
// (LockstepOptions::targeted = false, the reference the tests compare against).
// Inputs in simulated time only see samples stamped before the tick time (or written by the
// same executor), so the order in which processes finish a step never changes what a tick
// sees: a multi-process run is reproducible for a given seed.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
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

class Executor;

// The clock topic on which the master sends `executor` its steps once targeting is on.
std::string LockstepClockTopic(const std::string& executor);

// What an executor reports about when it next has work (see the protocol above).
struct LockstepWake {
  Time next_due{INT64_MAX};
  std::string topic;
  uint64_t at_count = 0;
  // True if the executor may have an activation in the step of time t with `written` counts.
  bool Due(Time t, const TopicCounts& written) const;
};

struct LockstepOptions {
  // false: every executor processes every step (the reference protocol, slower).
  bool targeted = true;
};

// Counts of the run so far, for reports: clock samples sent versus steps.
struct LockstepStats {
  uint64_t steps = 0;
  uint64_t steps_with_work = 0;  // steps sent to at least one executor
  uint64_t executor_steps = 0;   // clock samples sent (sum over executors)
};

class LockstepMaster {
 public:
  LockstepMaster(Participant& p, uint32_t expected_acks, LockstepOptions options = {});
  // The master's own writes (e.g. sensor data of the simulator) that executors must wait for.
  void CountOwnWrite(const std::string& topic, uint64_t n = 1) { own_.Add(topic, n); }
  // Publishes step k at time t to the executors with work in it and blocks until they
  // acknowledged it. Throws std::runtime_error naming the executors seen so far when `timeout`
  // (wall) expires; returns false (step not complete) as soon as `cancelled` says so (shutdown
  // while waiting).
  bool Step(Time t, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000),
            const std::function<bool()>& cancelled = {});
  // An executor of the simulator's own process, stepped on the caller's thread inside Step()
  // (no DDS round trip); not counted in `expected_acks`. `clock` is the executor's ManualClock.
  void AddLocal(Executor& executor, ManualClock& clock);
  // Waits until `expected_acks` clock readers are matched (executors started).
  bool WaitForExecutors(std::chrono::milliseconds timeout);
  uint64_t step() const { return step_; }
  // What the executors reported written up to their latest acks, per channel.
  TopicCounts Written() const;
  const LockstepStats& stats() const { return stats_; }

 private:
  struct Party {
    uint64_t last_ack = 0;
    bool seen = false;  // has acknowledged a step
    TopicCounts written;
    LockstepWake wake;
    std::unique_ptr<Writer<msg::SimClock>> clock;  // remote, once targeting
    Executor* local = nullptr;                     // in this process
    ManualClock* local_clock = nullptr;
  };
  bool Targeting();
  void TakeAcks();
  void Record(const msg::LockstepAck& a);

  Participant& participant_;
  LockstepOptions options_;
  Writer<msg::SimClock> clock_;
  Reader<msg::LockstepAck> acks_;
  uint32_t expected_;
  uint64_t step_ = 0;
  bool targeting_ = false;
  LockstepStats stats_;
  dds_entity_t ws_ = 0;
  Entity ws_owner_;
  Entity cond_owner_;
  std::map<std::string, Party> parties_;
  TopicCounts own_;
  std::vector<Received<msg::LockstepAck>> buf_;
  std::vector<Party*> due_, local_due_;
  std::unique_ptr<msg::LockstepAck> local_ack_ = std::make_unique<msg::LockstepAck>();
  uint32_t locals_ = 0;
};

}  // namespace delta::runtime
