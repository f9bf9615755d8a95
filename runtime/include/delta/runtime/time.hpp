#pragma once
// Time in the runtime: signed nanoseconds on the executor's clock (monotonic or simulated).
#include <chrono>
#include <cstdint>

namespace delta::runtime {

using Duration = std::chrono::nanoseconds;

// A point on an executor clock, in ns since the clock's epoch.
struct Time {
  int64_t ns = 0;
  friend auto operator<=>(const Time&, const Time&) = default;
  Time operator+(Duration d) const { return Time{ns + d.count()}; }
  Time operator-(Duration d) const { return Time{ns - d.count()}; }
  Duration operator-(Time o) const { return Duration{ns - o.ns}; }
  double seconds() const { return static_cast<double>(ns) * 1e-9; }
};

inline double ToSeconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }
inline Duration FromSeconds(double s) { return Duration{static_cast<int64_t>(s * 1e9)}; }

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
