#pragma once
// The one time type of the stack: a point on some clock in signed nanoseconds since that clock's
// epoch (monotonic on the robot, simulated in lockstep). Libraries take it as an argument and never
// read a clock; the runtime's executors supply it. Intervals inside control laws are double
// seconds (`dt_s`, `*_s`), derived from two Time values at the library's entry point.
#include <chrono>
#include <cmath>
#include <cstdint>

namespace delta::core {

using Duration = std::chrono::nanoseconds;

struct Time {
  int64_t ns = 0;
  friend auto operator<=>(const Time&, const Time&) = default;
  Time operator+(Duration d) const { return Time{ns + d.count()}; }
  Time operator-(Duration d) const { return Time{ns - d.count()}; }
  Duration operator-(Time o) const { return Duration{ns - o.ns}; }
  double seconds() const { return static_cast<double>(ns) * 1e-9; }
  // The point `s` seconds after the epoch, to the nearest nanosecond (tests and scripted times).
  static Time AtSeconds(double s) { return Time{std::llround(s * 1e9)}; }
};

inline double ToSeconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }
inline Duration FromSeconds(double s) { return Duration{static_cast<int64_t>(s * 1e9)}; }

}  // namespace delta::core
