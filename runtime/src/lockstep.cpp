#include "delta/runtime/lockstep.hpp"

#include <cctype>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "delta/runtime/executor.hpp"

namespace delta::runtime {

void TopicCounts::ToMsg(delta_msg_TopicCount (&out)[delta_msg_MAX_LOCKSTEP_TOPICS], uint8_t& n) const {
  if (counts_.size() > static_cast<size_t>(delta_msg_MAX_LOCKSTEP_TOPICS)) {
    throw std::length_error("lockstep: more than " + std::to_string(delta_msg_MAX_LOCKSTEP_TOPICS) + " topics");
  }
  n = 0;
  for (const auto& [topic, count] : counts_) {
    std::snprintf(out[n].topic, sizeof out[n].topic, "%s", topic.c_str());
    out[n].count = count;
    ++n;
  }
}

TopicCounts TopicCounts::FromMsg(const delta_msg_TopicCount (&in)[delta_msg_MAX_LOCKSTEP_TOPICS], uint8_t n) {
  TopicCounts c;
  for (uint8_t i = 0; i < n && i < delta_msg_MAX_LOCKSTEP_TOPICS; ++i) c.Set(in[i].topic, in[i].count);
  return c;
}

std::string LockstepClockTopic(const std::string& executor) {
  std::string name(msg::topic::kSimClock);
  name += '/';
  // Executor names hold '.' and other characters DDS topic names may not.
  for (char ch : executor) name += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' ? ch : '_';
  return name;
}

bool LockstepWake::Due(Time t, const TopicCounts& written) const {
  return next_due <= t || (!topic.empty() && written.Get(topic) >= at_count);
}

LockstepMaster::LockstepMaster(Participant& p, uint32_t expected_acks, LockstepOptions options)
    : participant_(p),
      options_(options),
      clock_(p, msg::topic::kSimClock, QosClass::kRequest),
      acks_(p, msg::topic::kLockstepAck, QosClass::kRequest, ReaderOptions{256}),
      expected_(expected_acks) {
  ws_ = CheckDds(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "creating lockstep waitset");
  ws_owner_ = Entity(ws_);
  dds_entity_t cond = CheckDds(dds_create_readcondition(acks_.handle(), DDS_ANY_STATE), "creating ack condition");
  cond_owner_ = Entity(cond);
  CheckDds(dds_waitset_attach(ws_, cond, 0), "attaching ack condition");
  buf_.reserve(256);
}

TopicCounts LockstepMaster::Written() const {
  TopicCounts total;
  for (const auto& [exec, party] : parties_) {
    for (const auto& [topic, n] : party.written.all()) total.Add(topic, n);
  }
  return total;
}

bool LockstepMaster::WaitForExecutors(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (clock_.matched() < expected_ || acks_.matched() < expected_) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void LockstepMaster::AddLocal(Executor& executor, ManualClock& clock) {
  Party& party = parties_[executor.name()];
  party.local = &executor;
  party.local_clock = &clock;
  ++locals_;
}

bool LockstepMaster::Targeting() {
  if (targeting_ || !options_.targeted || parties_.size() < expected_ + locals_) return targeting_;
  // Only once every executor's own clock reader is matched: a step sent before would be lost.
  for (auto& [name, party] : parties_) {
    if (party.local) continue;
    if (!party.clock)
      party.clock = std::make_unique<Writer<msg::SimClock>>(participant_, LockstepClockTopic(name), QosClass::kRequest);
    if (party.clock->matched() == 0) return false;
  }
  targeting_ = true;
  return true;
}

void LockstepMaster::Record(const msg::LockstepAck& a) {
  Party& party = parties_[a.executor];
  if (a.step < party.last_ack) return;
  party.last_ack = a.step;
  party.seen = true;
  party.written = TopicCounts::FromMsg(a.written, a.written_count);
  party.wake.next_due = Time{a.next_due_ns};
  party.wake.topic = a.wake_topic;
  party.wake.at_count = a.wake_at_count;
}

void LockstepMaster::TakeAcks() {
  buf_.clear();
  acks_.Take(buf_, 256);
  for (const auto& a : buf_) Record(a.value);
}

bool LockstepMaster::Step(Time t, std::chrono::milliseconds timeout, const std::function<bool()>& cancelled) {
  ++step_;
  ++stats_.steps;
  TopicCounts total = Written();
  for (const auto& [topic, n] : own_.all()) total.Add(topic, n);
  const bool targeted = Targeting();
  due_.clear();
  local_due_.clear();
  for (auto& [name, party] : parties_) {
    // Local executors get every step until they told when they next have work, as remote ones do.
    if (party.local && (!targeted || !party.seen || party.wake.Due(t, total)))
      local_due_.push_back(&party);
    else if (!party.local && targeted && party.wake.Due(t, total))
      due_.push_back(&party);
  }
  if (targeted && due_.empty() && local_due_.empty()) return true;
  ++stats_.steps_with_work;
  stats_.executor_steps += (targeted ? due_.size() : expected_) + local_due_.size();
  auto holder = std::make_unique<msg::SimClock>();
  msg::SimClock& c = *holder;
  total.ToMsg(c.written, c.written_count);
  c.header.stamp_ns = t.ns;
  c.header.sample_stamp_ns = t.ns;
  c.header.seq = static_cast<uint32_t>(step_);
  c.step = step_;
  c.time_ns = t.ns;
  c.expected_acks = targeted ? static_cast<uint32_t>(due_.size()) : expected_;
  if (targeted) {
    for (Party* party : due_) party->clock->Write(c);
  } else if (expected_ > 0) {
    clock_.Write(c);
  }
  // Meanwhile the local executors, here: within a step no party sees another's outputs.
  for (Party* party : local_due_) {
    party->local->ProcessStep(c, *party->local_clock, *local_ack_);
    Record(*local_ack_);
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    uint32_t done = 0;
    if (targeted) {
      for (const Party* party : due_) done += party->last_ack >= step_ ? 1 : 0;
    } else {
      for (const auto& [name, party] : parties_) done += !party.local && party.last_ack >= step_ ? 1 : 0;
    }
    if (done >= c.expected_acks) return true;
    if (cancelled && cancelled()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now > deadline) {
      std::string seen;
      for (const auto& [name, party] : parties_) seen += " " + name + "@" + std::to_string(party.last_ack);
      throw std::runtime_error("lockstep step " + std::to_string(step_) + ": " + std::to_string(done) + " of " +
                               std::to_string(c.expected_acks) +
                               " executors acknowledged; last acks:" + (seen.empty() ? std::string(" none") : seen));
    }
    // In slices, so that a cancellation is seen within 50 ms.
    const auto slice = std::min<std::chrono::nanoseconds>(deadline - now, std::chrono::milliseconds(50));
    CheckDds(dds_waitset_wait(ws_, nullptr, 0, slice.count()), "waiting for lockstep acks");
    TakeAcks();
  }
}

}  // namespace delta::runtime
