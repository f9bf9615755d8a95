#pragma once
// Touchdown of a landing robot, decided from signals that must agree (as a land detector does),
// held for a duration so that one noisy sample does not decide:
//   - the height of the contact arcs above the take-off floor is below touchdown_height_m,
//   - the vertical speed is below touchdown_speed_mps,
//   - the IMU reads gravity and no rotation,
//   - the commanded thrust has fallen below touchdown_thrust_ratio of what held the robot in the
//     air (the floor carries part of the weight).
// When the first three agree but the thrust does not fall (a model far off), touchdown is
// declared after disagree_duration_s and the reason says so.
#include <string>

#include "delta/core/time.hpp"

namespace delta::supervision {

struct TouchdownParams {
  double touchdown_height_m = 0.04;
  double touchdown_speed_mps = 0.1;
  double touchdown_thrust_ratio = 0.92;
  double touchdown_duration_s = 0.3;
  double disagree_duration_s = 2.0;
};

struct TouchdownSignals {
  double height_m = 1e9;  // contact arcs above the take-off floor
  double v_z_mps = 0.0;
  bool imu_at_rest = false;
  double thrust_ratio = 1.0;  // commanded thrust / thrust that held the robot in the air
};

class TouchdownDetector {
 public:
  explicit TouchdownDetector(TouchdownParams p = {}) : p_(p) {}
  // True once touchdown is decided at time t_s; `reason` then says on which signals.
  bool Update(core::Time now, const TouchdownSignals& s, std::string* reason);
  void Reset();

 private:
  TouchdownParams p_;
  double all_since_s_ = -1.0, still_since_s_ = -1.0;
};

}  // namespace delta::supervision
