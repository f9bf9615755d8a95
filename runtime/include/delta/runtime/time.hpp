#pragma once
// Clocks of the runtime. The time type itself is core::Time (shared with the libraries).
#include <chrono>
#include <cstdint>

#include "delta/core/time.hpp"

namespace delta::runtime {

using core::Duration;
using core::FromSeconds;
using core::Time;
using core::ToSeconds;

// Source of "now" for an executor. Tests inject ManualClock and step it with run_once(t).
class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time Now() const = 0;
};

// CLOCK_MONOTONIC: the only wall-time source outside the simulator's pacer.
class SteadyClock final : public Clock {
 public:
  Time Now() const override {
    return Time{std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now().time_since_epoch()).count()};
  }
};

// A clock that only moves when told to: tests and simulated time.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Time t = {}) : now_(t) {}
  Time Now() const override { return now_; }
  void Set(Time t) { now_ = t; }
  void Advance(Duration d) { now_ = now_ + d; }

 private:
  Time now_;
};

}  // namespace delta::runtime
