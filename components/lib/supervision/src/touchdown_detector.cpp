#include "delta/supervision/touchdown_detector.hpp"

#include <cmath>
#include <cstdio>

namespace delta::supervision {

void TouchdownDetector::Reset() { all_since_s_ = still_since_s_ = -1.0; }

bool TouchdownDetector::Update(core::Time now, const TouchdownSignals& s, std::string* reason) {
  const double t = now.seconds();
  const bool still =
      s.height_m < p_.touchdown_height_m && std::abs(s.v_z_mps) < p_.touchdown_speed_mps && s.imu_at_rest;
  const bool all = still && s.thrust_ratio < p_.touchdown_thrust_ratio;
  if (!still)
    still_since_s_ = -1.0;
  else if (still_since_s_ < 0)
    still_since_s_ = t;
  if (!all)
    all_since_s_ = -1.0;
  else if (all_since_s_ < 0)
    all_since_s_ = t;
  char b[160];
  if (all && t - all_since_s_ >= p_.touchdown_duration_s) {
    std::snprintf(b, sizeof b, "touchdown: %.3f m above the floor, %.3f m/s, IMU at rest, thrust at %.0f %% of hover",
                  s.height_m, s.v_z_mps, 100.0 * s.thrust_ratio);
    if (reason) *reason = b;
    return true;
  }
  if (still && t - still_since_s_ >= p_.disagree_duration_s) {
    std::snprintf(
        b, sizeof b,
        "touchdown: %.3f m above the floor, %.3f m/s, IMU at rest for %.1f s, but thrust still at %.0f %% of hover",
        s.height_m, s.v_z_mps, p_.disagree_duration_s, 100.0 * s.thrust_ratio);
    if (reason) *reason = b;
    return true;
  }
  return false;
}

}  // namespace delta::supervision
