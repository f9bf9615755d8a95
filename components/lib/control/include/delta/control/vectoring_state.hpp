#pragma once
// STANDING_STATE / VERTICAL_STATE of the ground controller (paper, "State Transition"): near the
// vertical, | pi/2 - |phi_b| | < phi_alpha (baselink roll phi_b, phi_alpha = 0.2 rad), the
// vectoring angles are constrained to 0 < phi_i < pi (propellers face outward). The paper
// switches on the threshold alone; a measured roll that hovers around it would then toggle the
// constraint every tick, so the switch back needs the roll to pass the threshold by `hysteresis`
// (0 reproduces the paper's rule exactly).
namespace delta::control {

enum class VectoringState { kStanding, kVertical };

struct VectoringStateParams {
  double threshold_rad = 0.2;  // phi_alpha
  double hysteresis_rad = 0.02;
};

class VectoringStateSwitch {
 public:
  explicit VectoringStateSwitch(VectoringStateParams p = {});
  // Updates with the baselink roll; returns the state for this tick.
  VectoringState Update(double baselink_roll_rad);
  VectoringState state() const { return state_; }

 private:
  VectoringStateParams p_;
  VectoringState state_ = VectoringState::kStanding;
};

}  // namespace delta::control
