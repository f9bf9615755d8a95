#include "delta/control/vectoring_state.hpp"

#include <cmath>
#include <stdexcept>

namespace delta::control {

VectoringStateSwitch::VectoringStateSwitch(VectoringStateParams p) : p_(p) {
  if (!(p.threshold_rad > 0.0) || !(p.hysteresis_rad >= 0.0) || p.hysteresis_rad >= p.threshold_rad) {
    throw std::invalid_argument("vectoring state switch: need threshold > 0 and 0 <= hysteresis < threshold");
  }
}

VectoringState VectoringStateSwitch::Update(double roll) {
  const double from_vertical = std::abs(M_PI / 2.0 - std::abs(roll));
  if (state_ == VectoringState::kStanding && from_vertical < p_.threshold_rad)
    state_ = VectoringState::kVertical;
  else if (state_ == VectoringState::kVertical && from_vertical > p_.threshold_rad + p_.hysteresis_rad)
    state_ = VectoringState::kStanding;
  return state_;
}

}  // namespace delta::control
