#pragma once
// The deterministic executor: one thread, an ordered list of component steps, activated by a
// period or by a trigger input.
//
// Chain mode: before each member's step its component's inputs are sampled; right after the
//   step its outputs are written, so the next member in the same process sees them in the same
//   tick (in-process delivery is synchronous).
// LET mode (logical execution time): all inputs are sampled at the start of the period, and all
//   outputs are written at the start of the next period (= the end of this one).
// Timing: absolute periods on the executor clock; on overrun missed activations are skipped and
//   counted, never run in a burst.
// Simulated time (RunSimTime): the executor advances only on SimClock samples and acknowledges
//   each step with a LockstepAck after running the ticks due up to that time (see lockstep.hpp).
#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "delta/runtime/component.hpp"
#include "delta/runtime/health.hpp"
#include "delta/runtime/lockstep.hpp"
#include "delta/runtime/stats.hpp"
#include "delta/runtime/thread_policy.hpp"
#include "delta/runtime/time.hpp"

namespace delta::runtime {

enum class OutputMode { kChain, kLet };

struct ExecutorMember {
  ComponentRecord* component = nullptr;
  const StepSpec* step = nullptr;
  ComponentHealth* health = nullptr;
};

struct ExecutorSpec {
  std::string name;                  // "<process>/<executor>"
  std::optional<Duration> period;    // periodic activation ...
  InputPortBase* trigger = nullptr;  // ... or activation by new data on this input
  uint32_t trigger_every = 1;        // ... on every n-th sample of it
  OutputMode mode = OutputMode::kChain;
  std::vector<ExecutorMember> members;
  ThreadPolicy thread;  // applied by the executor's thread before it first runs
};

struct ExecutorStatsSnapshot {
  uint64_t ticks = 0, overruns = 0, skipped = 0;
  double tick_mean_us = 0, tick_max_us = 0, tick_p99_us = 0, jitter_p99_us = 0;
};

class Executor final : public RunRequester {
 public:
  // `sim_time`: sampling hides samples stamped at or after the tick time unless this executor
  // wrote them (deterministic multi-process lockstep).
  Executor(ExecutorSpec spec, const Clock& clock, bool sim_time = false);
  ~Executor() override;
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // One activation at time t: LET flush, sampling, steps, chain flush. Used directly by tests.
  void RunOnce(Time t);
  // Real-time loop on the executor clock until Stop().
  void Run();
  // Lockstep loop: processes SimClock samples, runs the ticks due, acknowledges each step.
  // `clock` must be the ManualClock given to the constructor.
  void RunSimTime(Participant& p, ManualClock& clock);
  // One lockstep step: waits for the step's inputs, runs the activations due up to its time and
  // fills its acknowledgement. RunSimTime's body; the simulator calls it directly for executors
  // hosted in its own process (LockstepMaster::AddLocal), on its thread, without a DDS round trip.
  void ProcessStep(const msg::SimClock& step, ManualClock& clock, msg::LockstepAck& ack);
  // Thread-safe; wakes the loop.
  void Stop();
  // Thread-safe (real time): run the members now, out of schedule; the periodic schedule and
  // trigger counting stay as they are.
  void RequestRun() override;
  bool stopping() const { return stop_.load(); }
  // Queues work (parameter changes) to run on the executor thread before the next tick.
  void Post(std::function<void()> fn);

  ExecutorStatsSnapshot Stats() const;
  const std::string& name() const { return spec_.name; }
  const ExecutorSpec& spec() const { return spec_; }

  // Accounting for the real-time loop, exposed for tests: given the scheduled start of a
  // tick and its end, returns the next scheduled start (skipping missed ones).
  Time NextActivation(Time scheduled, Time end);

 private:
  void AwaitStepInputs(const msg::SimClock& step, const TopicCounts& expected);
  uint32_t RunDueTicks(Time t, ManualClock& clock);
  void RunMember(ExecutorMember& m, Time t);
  bool CheckRequiredInputs(ExecutorMember& m, Time t);
  SampleGate Gate(Time t) const;
  void SampleInputs(ComponentRecord& c, Time t);
  void FlushOutputs(ComponentRecord& c, Time t);
  void PublishSafe(ComponentRecord& c, Time t);
  void ApplyPosted();
  void RecordTick(double duration_us, double jitter_us);
  // True when the trigger input has completed another batch of `trigger_every` samples.
  bool TriggerDue(Time t);
  // When this executor next has work, for the lockstep master (see lockstep.hpp).
  LockstepWake Wake(const std::optional<Time>& next_periodic) const;

  ExecutorSpec spec_;
  const Clock& clock_;
  bool sim_time_;
  uint64_t trigger_batch_ = 0;
  // Simulated time: the next periodic activation, acks sent, inputs that timed out.
  std::optional<Time> sim_next_;
  uint32_t ack_seq_ = 0, input_timeouts_ = 0;
  std::shared_ptr<spdlog::logger> sim_log_;
  std::vector<ComponentRecord*> components_;  // distinct, in member order
  std::vector<dds_instance_handle_t> own_writers_;
  std::vector<std::optional<Time>> last_tick_;  // per member
  std::vector<uint64_t> member_ticks_;
  std::atomic<bool> stop_{false};
  dds_entity_t guard_ = 0;
  dds_entity_t run_guard_ = 0;
  std::atomic<bool> run_requested_{false};
  // Resets the run request; true if one was pending.
  bool TakeRunRequest();
  mutable std::mutex mu_;  // stats_, posted_
  std::vector<std::function<void()>> posted_;
  ExecutorStatsSnapshot counters_;
  SampleWindow durations_us_{1024};
  SampleWindow jitter_us_{1024};
};

}  // namespace delta::runtime
