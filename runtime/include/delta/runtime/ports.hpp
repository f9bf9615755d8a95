#pragma once
// Input and output ports. Components see only these; the runtime owns the DDS readers and
// writers behind them and decides when inputs are sampled and outputs written.
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "delta/runtime/qos.hpp"
#include "delta/runtime/time.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::runtime {

// Extra reader history in simulated time: a lockstep executor left out of steps for up to this
// many samples of one input still receives all of them (the longest gap in the bringups is a
// 50 ms watchdog, 10 samples of a 200 Hz topic).
inline constexpr int kSimTimeExtraDepth = 64;

struct InputOptions {
  bool required = true;             // the step does not run without a valid sample
  std::optional<Duration> max_age;  // older samples are invalid (checked by the executor)
  size_t queue = 1;                 // samples kept per tick; >1 for request/command topics
};

// Decides which received samples a tick may see. In simulated time a sample is visible only if
// it was published at an earlier time step or by the sampling executor itself, so that the
// order in which processes finish a lockstep step cannot change the result.
struct SampleGate {
  bool filter_by_stamp = false;
  Time tick_time{};
  std::span<const dds_instance_handle_t> own_writers;
  bool Admits(int64_t stamp_ns, dds_instance_handle_t writer) const {
    if (!filter_by_stamp || stamp_ns < tick_time.ns) return true;
    for (auto w : own_writers) {
      if (w == writer) return true;
    }
    return false;
  }
};

class InputPortBase {
 public:
  InputPortBase(std::string name, std::string topic, QosClass qos, InputOptions o)
      : name_(std::move(name)), topic_(std::move(topic)), qos_(qos), options_(o) {}
  virtual ~InputPortBase() = default;

  virtual void Attach(Participant& p, bool sim_time) = 0;
  // Moves newly arrived samples into the port's holding buffer; returns how many samples the
  // port has received in total (lockstep waits on this count).
  virtual uint64_t Pull() = 0;
  // Makes the newest admitted sample the port's value; admitted samples leave the buffer.
  virtual void Sample(Time now, const SampleGate& gate) = 0;
  // True when a Sample with this gate would bring a new sample (trigger in simulated time).
  virtual bool HasAdmissible(const SampleGate& gate) const = 0;
  // Samples received so far that this gate admits (all of them in real time). In simulated time
  // a sample of the current step may or may not have arrived yet; it must not count.
  virtual uint64_t AdmissibleTotal(const SampleGate& gate) const = 0;
  virtual dds_entity_t reader_handle() const = 0;

  const std::string& name() const { return name_; }
  const std::string& topic() const { return topic_; }
  QosClass qos() const { return qos_; }
  const InputOptions& options() const { return options_; }
  bool required() const { return options_.required; }
  bool has_value() const { return has_value_; }
  // True when the last sampling brought at least one new sample.
  bool updated() const { return updated_; }
  Time received_at() const { return received_at_; }
  Duration age(Time now) const { return now - received_at_; }
  // Has a sample and it is not older than max_age.
  bool valid(Time now) const { return has_value_ && (!options_.max_age || age(now) <= *options_.max_age); }

 protected:
  std::string name_, topic_;
  QosClass qos_;
  InputOptions options_;
  bool has_value_ = false;
  bool updated_ = false;
  Time received_at_{};
};

template <class T>
class InputPort final : public InputPortBase {
 public:
  using InputPortBase::InputPortBase;

  void Attach(Participant& p, bool sim_time) override {
    ReaderOptions ro;
    // In simulated time a sample from the current step must not displace the previous one, and
    // the lockstep master may leave this executor out of steps (lockstep.hpp) while samples
    // arrive: every one of them must still be there when it next runs.
    ro.depth = static_cast<int>(options_.queue) + (sim_time ? kSimTimeExtraDepth : 0);
    if (qos_ == QosClass::kRequest) ro.depth = 0;  // class default (keep-last-32)
    reader_ = Reader<T>(p, topic_, qos_, ro);
    held_.reserve(64);
    taken_.reserve(64);
    tick_.reserve(options_.queue);
  }

  uint64_t Pull() override {
    taken_.clear();
    const size_t n = reader_.Take(taken_, 64);
    for (size_t i = 0; i < n; ++i) held_.push_back(taken_[i]);
    received_total_ += n;
    return received_total_;
  }

  bool HasAdmissible(const SampleGate& gate) const override {
    for (const auto& r : held_) {
      if (gate.Admits(r.value.header.stamp_ns, r.publication)) return true;
    }
    return false;
  }

  uint64_t AdmissibleTotal(const SampleGate& gate) const override {
    uint64_t hidden = 0;
    for (const auto& r : held_) hidden += gate.Admits(r.value.header.stamp_ns, r.publication) ? 0 : 1;
    return received_total_ - hidden;
  }

  void Sample(Time now, const SampleGate& gate) override {
    updated_ = false;
    tick_.clear();
    Pull();
    // Samples from the future (simulated time) wait in held_ for a later tick.
    size_t keep = 0;
    for (size_t i = 0; i < held_.size(); ++i) {
      const auto& r = held_[i];
      if (gate.Admits(r.value.header.stamp_ns, r.publication)) {
        latest_ = r.value;
        has_value_ = true;
        updated_ = true;
        received_at_ = now;
        if (tick_.size() == options_.queue) tick_.erase(tick_.begin());
        tick_.push_back(r.value);
      } else {
        held_[keep++] = r;
      }
    }
    held_.resize(keep);
  }

  // The newest sample; precondition has_value().
  const T& value() const { return latest_; }
  // Samples received by this tick's sampling, oldest first (at most options().queue).
  std::span<const T> received() const { return tick_; }

  dds_entity_t reader_handle() const override { return reader_.handle(); }

 private:
  Reader<T> reader_;
  T latest_{};
  std::vector<Received<T>> taken_;
  std::vector<Received<T>> held_;
  std::vector<T> tick_;
  uint64_t received_total_ = 0;
};

class OutputPortBase {
 public:
  OutputPortBase(std::string name, std::string topic, QosClass qos)
      : name_(std::move(name)), topic_(std::move(topic)), qos_(qos) {}
  virtual ~OutputPortBase() = default;
  virtual void Attach(Participant& p) = 0;
  // Writes pending samples, stamping header.stamp_ns = now and a sequence number.
  virtual void Flush(Time now) = 0;
  // Replaces anything pending by the declared safe value (if any) and writes it.
  virtual bool PublishSafe(Time now) = 0;
  virtual dds_instance_handle_t publication_handle() const = 0;
  virtual void Discard() = 0;
  const std::string& name() const { return name_; }
  const std::string& topic() const { return topic_; }
  QosClass qos() const { return qos_; }
  uint64_t written() const { return written_; }

 protected:
  std::string name_, topic_;
  QosClass qos_;
  uint64_t written_ = 0;
};

template <class T>
class OutputPort final : public OutputPortBase {
 public:
  static constexpr size_t kMaxPerTick = 8;
  using OutputPortBase::OutputPortBase;

  void Attach(Participant& p) override {
    writer_ = Writer<T>(p, topic_, qos_);
    pending_.reserve(kMaxPerTick);
    CheckDds(dds_get_instance_handle(writer_.handle(), &handle_), "instance handle of writer '" + topic_ + "'");
  }
  // Queues a sample for publication at the end of the step (chain) or period (LET).
  void Publish(const T& sample) {
    if (pending_.size() == kMaxPerTick) {
      throw std::length_error("output '" + name_ + "' on '" + topic_ + "': more than " + std::to_string(kMaxPerTick) +
                              " samples in one tick");
    }
    pending_.push_back(sample);
  }
  // Value written instead of the component's outputs when its step fails or its required
  // inputs are missing (e.g. zero thrust, disarmed).
  void SetSafeValue(const T& v) { safe_ = v; }

  void Flush(Time now) override {
    for (auto& s : pending_) Write(s, now);
    pending_.clear();
  }
  bool PublishSafe(Time now) override {
    pending_.clear();
    if (!safe_) return false;
    T s = *safe_;
    if constexpr (requires { s.header.sample_stamp_ns; }) s.header.sample_stamp_ns = now.ns;
    Write(s, now);
    return true;
  }
  void Discard() override { pending_.clear(); }
  dds_instance_handle_t publication_handle() const override { return handle_; }
  uint32_t matched() const { return writer_.matched(); }

 private:
  void Write(T& s, Time now) {
    if constexpr (requires { s.header.stamp_ns; }) {
      s.header.stamp_ns = now.ns;
      s.header.seq = ++seq_;
    }
    writer_.Write(s);
    ++written_;
  }
  Writer<T> writer_;
  std::vector<T> pending_;
  std::optional<T> safe_;
  uint32_t seq_ = 0;
  dds_instance_handle_t handle_ = 0;
};

}  // namespace delta::runtime
