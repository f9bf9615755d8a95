#include "delta/runtime/executor.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "delta/runtime/error.hpp"
#include "delta/runtime/lockstep.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::runtime {

namespace {

std::string FormatSeconds(Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", ToSeconds(d));
  return buf;
}

}  // namespace

Executor::Executor(ExecutorSpec spec, const Clock& clock, bool sim_time)
    : spec_(std::move(spec)), clock_(clock), sim_time_(sim_time) {
  if (!spec_.period && !spec_.trigger) {
    throw ConfigError("executor '" + spec_.name + "': needs a period or a trigger input");
  }
  if (spec_.period && spec_.period->count() <= 0) {
    throw ConfigError("executor '" + spec_.name + "': period must be positive");
  }
  if (spec_.mode == OutputMode::kLet && !spec_.period) {
    throw ConfigError("executor '" + spec_.name + "': LET mode needs a period (outputs are written at its end)");
  }
  for (auto& m : spec_.members) {
    DELTA_DEMAND(m.component && m.step && m.health);
    if (std::find(components_.begin(), components_.end(), m.component) == components_.end()) {
      components_.push_back(m.component);
      for (auto& o : m.component->outputs) own_writers_.push_back(o->publication_handle());
    }
  }
  last_tick_.resize(spec_.members.size());
  member_ticks_.resize(spec_.members.size(), 0);
  guard_ = CheckDds(dds_create_guardcondition(DDS_CYCLONEDDS_HANDLE),
                    "creating guard condition of executor '" + spec_.name + "'");
  run_guard_ =
      CheckDds(dds_create_guardcondition(DDS_CYCLONEDDS_HANDLE), "creating run guard of executor '" + spec_.name + "'");
}

Executor::~Executor() {
  if (guard_ > 0) dds_delete(guard_);
  if (run_guard_ > 0) dds_delete(run_guard_);
}

void Executor::RequestRun() {
  run_requested_.store(true);
  dds_set_guardcondition(run_guard_, true);
}

bool Executor::TakeRunRequest() {
  // Guard first: a request racing with this call then wakes the loop once more, harmlessly.
  dds_set_guardcondition(run_guard_, false);
  return run_requested_.exchange(false);
}

void Executor::Stop() {
  stop_.store(true);
  dds_set_guardcondition(guard_, true);
}

void Executor::Post(std::function<void()> fn) {
  std::lock_guard l(mu_);
  posted_.push_back(std::move(fn));
}

void Executor::ApplyPosted() {
  std::vector<std::function<void()>> work;
  {
    std::lock_guard l(mu_);
    if (posted_.empty()) return;
    work.swap(posted_);
  }
  for (auto& fn : work) fn();
}

SampleGate Executor::Gate(Time t) const {
  SampleGate gate;
  gate.filter_by_stamp = sim_time_;
  gate.tick_time = t;
  gate.own_writers = own_writers_;
  return gate;
}

void Executor::SampleInputs(ComponentRecord& c, Time t) {
  const SampleGate gate = Gate(t);
  for (auto& in : c.inputs) in->Sample(t, gate);
}

void Executor::FlushOutputs(ComponentRecord& c, Time t) {
  for (auto& o : c.outputs) o->Flush(t);
}

void Executor::PublishSafe(ComponentRecord& c, Time t) {
  for (auto& o : c.outputs) o->PublishSafe(t);
}

bool Executor::CheckRequiredInputs(ExecutorMember& m, Time t) {
  for (auto& in : m.component->inputs) {
    if (!in->required() || in->valid(t)) continue;
    std::string why;
    if (!in->has_value()) {
      why = "waiting for required input '" + in->name() + "' on '" + in->topic() + "'";
      m.health->Set(delta_msg_COMP_STARTING, why);
    } else {
      why = "required input '" + in->name() + "' on '" + in->topic() + "' is stale: age " + FormatSeconds(in->age(t)) +
            " > max_age " + FormatSeconds(*in->options().max_age);
      m.health->Set(delta_msg_COMP_DEGRADED, why);
    }
    return false;
  }
  return true;
}

void Executor::RunMember(ExecutorMember& m, Time t) {
  const size_t idx = static_cast<size_t>(&m - spec_.members.data());
  if (spec_.mode == OutputMode::kChain) SampleInputs(*m.component, t);
  if (!CheckRequiredInputs(m, t)) {
    PublishSafe(*m.component, t);
    return;
  }
  TickContext ctx;
  ctx.now = t;
  ctx.dt = last_tick_[idx] ? t - *last_tick_[idx] : Duration{0};
  ctx.tick = ++member_ticks_[idx];
  ctx.log = m.component->logger.get();
  last_tick_[idx] = t;
  StepStatus status;
  try {
    status = m.step->fn(ctx);
  } catch (const std::exception& e) {
    status = StepStatus::Error(std::string("step threw: ") + e.what());
  }
  m.health->CountTick();
  if (!status.ok) {
    m.health->CountError();
    m.health->Set(delta_msg_COMP_ERROR, "step '" + m.step->name + "': " + status.message);
    for (auto& o : m.component->outputs) o->Discard();
    PublishSafe(*m.component, t);
    return;
  }
  m.health->Set(delta_msg_COMP_ACTIVE, status.message);
  if (spec_.mode == OutputMode::kChain) FlushOutputs(*m.component, clock_.Now());
}

void Executor::RunOnce(Time t) {
  ApplyPosted();
  if (spec_.mode == OutputMode::kLet) {
    // The previous period ends now: its outputs become visible, then this period samples.
    for (auto* c : components_) FlushOutputs(*c, t);
    for (auto* c : components_) SampleInputs(*c, t);
  }
  for (auto& m : spec_.members) RunMember(m, t);
}

Time Executor::NextActivation(Time scheduled, Time end) {
  const Duration period = *spec_.period;
  Time next = scheduled + period;
  if (end >= next) {
    const int64_t missed = (end - next).count() / period.count() + 1;
    std::lock_guard l(mu_);
    ++counters_.overruns;
    counters_.skipped += static_cast<uint64_t>(missed);
    next = next + period * missed;
  }
  return next;
}

void Executor::RecordTick(double duration_us, double jitter_us) {
  std::lock_guard l(mu_);
  ++counters_.ticks;
  durations_us_.Add(duration_us);
  jitter_us_.Add(jitter_us);
}

ExecutorStatsSnapshot Executor::Stats() const {
  std::lock_guard l(mu_);
  ExecutorStatsSnapshot s = counters_;
  s.tick_mean_us = durations_us_.mean();
  s.tick_max_us = durations_us_.max();
  s.tick_p99_us = durations_us_.Quantile(0.99);
  s.jitter_p99_us = jitter_us_.Quantile(0.99);
  return s;
}

bool Executor::TriggerDue(Time t) {
  // Counting received samples (not wake-ups) makes the decimation the same in real and simulated
  // time; pulling also drains the reader, so a skipped sample does not wake the waitset again.
  spec_.trigger->Pull();
  const uint64_t batch = spec_.trigger->AdmissibleTotal(Gate(t)) / spec_.trigger_every;
  if (batch == trigger_batch_) return false;
  trigger_batch_ = batch;
  return true;
}

void Executor::Run() {
  dds_entity_t ws =
      CheckDds(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "creating waitset of executor '" + spec_.name + "'");
  Entity ws_owner(ws);
  CheckDds(dds_waitset_attach(ws, guard_, 0), "attaching guard condition");
  CheckDds(dds_waitset_attach(ws, run_guard_, 2), "attaching run guard");
  dds_entity_t cond = 0;
  if (spec_.trigger) {
    cond = CheckDds(dds_create_readcondition(spec_.trigger->reader_handle(), DDS_ANY_STATE), "creating read condition");
    CheckDds(dds_waitset_attach(ws, cond, 1), "attaching trigger of executor '" + spec_.name + "'");
  }
  Entity cond_owner(cond);
  Time next = clock_.Now();
  while (!stop_.load()) {
    Time scheduled{};
    bool requested = false;
    if (spec_.trigger) {
      dds_attach_t xs[3];
      // The period, when also given, is a watchdog: the members run even without trigger data,
      // so that stale-input handling (safe outputs) still happens.
      const dds_duration_t timeout = spec_.period ? spec_.period->count() : DDS_MSECS(100);
      dds_return_t n = dds_waitset_wait(ws, xs, 3, timeout);
      CheckDds(n, "waiting in executor '" + spec_.name + "'");
      if (stop_.load()) break;
      requested = TakeRunRequest();
      // Pulled even on a requested run, so that trigger counting sees every sample.
      const bool due = n > 0 && TriggerDue(clock_.Now());
      if (!due && !requested && !(n == 0 && spec_.period)) continue;
      scheduled = clock_.Now();
    } else {
      for (Time now = clock_.Now(); now < next && !stop_.load() && !run_requested_.load(); now = clock_.Now()) {
        CheckDds(dds_waitset_wait(ws, nullptr, 0, (next - now).count()), "waiting in executor '" + spec_.name + "'");
      }
      if (stop_.load()) break;
      requested = TakeRunRequest() && clock_.Now() < next;
      scheduled = requested ? clock_.Now() : next;
    }
    const Time start = clock_.Now();
    RunOnce(scheduled);
    const Time end = clock_.Now();
    RecordTick(static_cast<double>((end - start).count()) * 1e-3,
               static_cast<double>(std::max<int64_t>(0, (start - scheduled).count())) * 1e-3);
    // A requested run leaves the periodic schedule alone.
    if (!spec_.trigger && !requested) next = NextActivation(scheduled, end);
  }
}

LockstepWake Executor::Wake(const std::optional<Time>& next_periodic) const {
  LockstepWake w;
  if (spec_.period && next_periodic) w.next_due = *next_periodic;
  if (spec_.trigger) {
    // TriggerDue fires when the admissible count reaches the next multiple of trigger_every;
    // the master compares with samples written, which is never less.
    w.topic = spec_.trigger->topic();
    w.at_count = (trigger_batch_ + 1) * spec_.trigger_every;
  }
  return w;
}

void Executor::RunSimTime(Participant& p, ManualClock& clock) {
  Reader<msg::SimClock> clock_reader(p, msg::topic::kSimClock, QosClass::kRequest, ReaderOptions{256});
  Writer<msg::LockstepAck> ack_writer(p, msg::topic::kLockstepAck, QosClass::kRequest);
  dds_entity_t ws =
      CheckDds(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "creating waitset of executor '" + spec_.name + "'");
  Entity ws_owner(ws);
  CheckDds(dds_waitset_attach(ws, guard_, 0), "attaching guard condition");
  Entity clock_cond(
      CheckDds(dds_create_readcondition(clock_reader.handle(), DDS_ANY_STATE), "creating read condition"));
  CheckDds(dds_waitset_attach(ws, clock_cond.get(), 1), "attaching sim clock");
  // Once the master targets steps, only those with work for this executor arrive here.
  Reader<msg::SimClock> own_clock_reader(p, LockstepClockTopic(spec_.name), QosClass::kRequest, ReaderOptions{256});
  Entity own_clock_cond(
      CheckDds(dds_create_readcondition(own_clock_reader.handle(), DDS_ANY_STATE), "creating read condition"));
  CheckDds(dds_waitset_attach(ws, own_clock_cond.get(), 2), "attaching own sim clock");
  std::vector<Received<msg::SimClock>> steps;
  auto ack = std::make_unique<msg::LockstepAck>();
  while (!stop_.load()) {
    CheckDds(dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100)), "waiting for sim clock in '" + spec_.name + "'");
    if (stop_.load()) break;
    steps.clear();
    clock_reader.Take(steps, 256);
    own_clock_reader.Take(steps, 256);
    // The master sends a step only after all acks of the previous one: at most the switch from
    // the shared to the own topic can put two steps here, in either order.
    std::sort(steps.begin(), steps.end(), [](const auto& a, const auto& b) { return a.value.step < b.value.step; });
    for (const auto& s : steps) {
      ProcessStep(s.value, clock, *ack);
      ack_writer.Write(*ack);
    }
  }
}

void Executor::ProcessStep(const msg::SimClock& step, ManualClock& clock, msg::LockstepAck& ack) {
  DELTA_DEMAND(&clock == &clock_);
  if (!sim_log_) sim_log_ = MakeLogger(spec_.name);
  const Time t{step.time_ns};
  // Everything written before this step must be here before any tick of it runs; otherwise
  // the result would depend on delivery timing across processes.
  const TopicCounts expected = TopicCounts::FromMsg(step.written, step.written_count);
  AwaitStepInputs(step, expected);
  const uint32_t ticks = RunDueTicks(t, clock);
  clock.Set(t);
  TopicCounts mine;
  for (auto* c : components_) {
    for (auto& o : c->outputs) mine.Add(o->topic(), o->written());
  }
  std::map<std::string, uint64_t> extra;
  for (auto* c : components_) {
    for (const auto* io : c->external_io) io->AddLockstepCounts(extra);
  }
  for (const auto& [k, v] : extra) mine.Add(k, v);
  ack = msg::LockstepAck{};
  std::snprintf(ack.executor, sizeof ack.executor, "%s", spec_.name.c_str());
  ack.header.stamp_ns = t.ns;
  ack.header.sample_stamp_ns = t.ns;
  ack.header.seq = ++ack_seq_;
  ack.step = step.step;
  ack.time_ns = t.ns;
  ack.ticks_run = ticks;
  ack.input_timeouts = input_timeouts_;
  mine.ToMsg(ack.written, ack.written_count);
  const LockstepWake wake = Wake(sim_next_);
  ack.next_due_ns = wake.next_due.ns;
  std::snprintf(ack.wake_topic, sizeof ack.wake_topic, "%s", wake.topic.c_str());
  ack.wake_at_count = wake.at_count;
}

// Waits until every input and external I/O has what the step announces (bounded, counted).
void Executor::AwaitStepInputs(const msg::SimClock& step, const TopicCounts& expected) {
  for (auto* c : components_) {
    for (auto& in : c->inputs) {
      const uint64_t want = expected.Get(in->topic());
      const auto deadline = std::chrono::steady_clock::now() + kLockstepInputTimeout;
      while (in->Pull() < want && !stop_.load()) {
        if (std::chrono::steady_clock::now() > deadline) {
          ++input_timeouts_;
          sim_log_->warn("step {}: input '{}' on '{}' has {} of {} samples after {} ms; the run is not reproducible",
                         step.step, in->name(), in->topic(), in->Pull(), want,
                         std::chrono::duration_cast<std::chrono::milliseconds>(kLockstepInputTimeout).count());
          break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
    }
  }
  for (auto* c : components_) {
    for (auto* io : c->external_io) io->LockstepWait(expected.all());
  }
}

// The ticks due at step time t: the trigger's, then the periodic ones up to t; how many ran.
uint32_t Executor::RunDueTicks(Time t, ManualClock& clock) {
  uint32_t ticks = 0;
  auto run = [&](Time at) {
    clock.Set(at);
    const auto start = std::chrono::steady_clock::now();
    RunOnce(at);
    RecordTick(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count(), 0.0);
    ++ticks;
  };
  bool triggered = false;
  if (spec_.trigger) {
    // Admissible first: a sample hidden in this step (stamped at t) must still count in the next.
    spec_.trigger->Pull();
    if (spec_.trigger->HasAdmissible(Gate(t)) && TriggerDue(t)) {
      run(t);
      triggered = true;
    }
  }
  if (spec_.period) {
    if (!sim_next_)
      sim_next_ = Time{((t.ns + spec_.period->count() - 1) / spec_.period->count()) * spec_.period->count()};
    if (spec_.trigger) {
      // As in real time, the period of a triggered executor is a watchdog: it runs only when
      // no trigger came for a whole period.
      if (triggered)
        sim_next_ = t + *spec_.period;
      else if (*sim_next_ <= t) {
        run(t);
        sim_next_ = t + *spec_.period;
      }
    } else {
      for (; *sim_next_ <= t; *sim_next_ = *sim_next_ + *spec_.period) run(*sim_next_);
    }
  }
  return ticks;
}

}  // namespace delta::runtime
