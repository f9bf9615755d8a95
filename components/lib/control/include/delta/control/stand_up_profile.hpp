#pragma once
// The baselink roll target while standing up (paper, "Stand-up Motion"): from `from` to `to` over
// `duration` by the minimum-jerk trajectory, with its rate and acceleration as feed-forward, or by
// linear interpolation for comparison. The paper's 11th-order minimum-jerk polynomial with
// position/rate/acceleration fixed at both ends is the classic quintic (its higher coefficients
// vanish: the boundary conditions fix six coefficients and the minimum of the jerk integral sets
// the rest to zero), so the closed form is used:
//   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5,  tau = t / T.
namespace delta::control {

enum class StandUpShape { kMinimumJerk, kLinear };

struct ProfileSample {
  double angle = 0.0, rate = 0.0, acceleration = 0.0;  // rad, rad/s, rad/s^2
};

class StandUpProfile {
 public:
  // Throws std::invalid_argument for a non-positive or non-finite duration or non-finite angles.
  StandUpProfile(double from_rad, double to_rad, double duration_s, StandUpShape shape);
  // Clamped to the ends outside [0, duration]: before the start it holds `from`, after it `to`.
  ProfileSample At(double elapsed_s) const;
  double duration() const { return duration_; }

 private:
  double from_, delta_, duration_;
  StandUpShape shape_;
};

}  // namespace delta::control
