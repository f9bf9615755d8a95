#pragma once
// An update interval checked instead of clamped in silence. Zero is a second update at the same
// time (several requests in one tick) and fine; negative means time ran backwards (a caller's bug
// or a clock reset); above `max_s` the caller stalled (a hung process, a late tick). The caller
// keeps its rule for what to do with such an interval and reports what this returns.
#include <cstdio>
#include <string>

namespace delta::core {

// "" when dt_s is in [0, max_s]; otherwise what is wrong, starting with `what`.
inline std::string ImplausibleInterval(double dt_s, double max_s, const std::string& what) {
  char buf[200];
  if (dt_s < 0) {
    std::snprintf(buf, sizeof buf, "%s: time went back by %.6f s", what.c_str(), -dt_s);
  } else if (dt_s > max_s) {
    std::snprintf(buf, sizeof buf, "%s: %.3f s since the previous update (more than %.3f s)", what.c_str(), dt_s,
                  max_s);
  } else {
    return {};
  }
  return buf;
}

}  // namespace delta::core
