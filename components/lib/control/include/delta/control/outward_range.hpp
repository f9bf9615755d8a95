#pragma once
// The vectoring range of each rotor near vertical: the paper's outward range (0 < phi < pi, its
// eq. rolling_gimbal_range) on the winding the multi-turn gimbal is on, widened while the
// whole-body IK manipulates (its reaching shapes hold only with a rotor turned inward; a full
// release let the allocation swing a gimbal through a whole turn, which the paper's constraint
// exists to prevent) and narrowed back afterwards at a bounded rate, so that a rotor that turned
// inward is walked back out instead of being clamped there in one tick.
#include <Eigen/Core>

namespace delta::control {

class OutwardRange {
 public:
  explicit OutwardRange(double return_rate_radps = 0.5, double widening_rad = 1.75)
      : rate_(return_rate_radps), widening_(widening_rad) {}
  // One tick: `released` (manipulating: widened) or not, the rotors' measured angles, the
  // interval; the per-rotor bounds. Always true (the problem stays vertical).
  bool Update(bool released, const Eigen::VectorXd& phi, double dt, Eigen::VectorXd& lower, Eigen::VectorXd& upper);
  bool returning() const { return returning_; }  // a rotor is still outside the outward range

 private:
  double rate_, widening_;
  bool was_released_ = false, returning_ = false;
  Eigen::VectorXd base_, lo_, hi_, release_base_;  // the winding, and the widening of [0, pi] on it (lo <= 0, hi >= pi)
};

}  // namespace delta::control
