#pragma once
// Electrical power of one rotor at a thrust, by momentum theory with a figure of merit:
// P = T^1.5 / (FM sqrt(2 rho A)), for the original 9-inch propellers. The twin draws this power
// (battery sag) and the scenarios report it; the paper estimated its figures from thrust, voltage
// and PWM on the real motors, so absolute values differ (see the demo report).
#include <algorithm>
#include <cmath>

namespace delta::model {

inline double RotorPower_W(double thrust_N) {
  constexpr double kRho = 1.225, kRadius = 0.1143, kFigureOfMerit = 0.6;
  constexpr double kArea = M_PI * kRadius * kRadius;
  return std::pow(std::max(0.0, thrust_N), 1.5) / (kFigureOfMerit * std::sqrt(2.0 * kRho * kArea));
}

}  // namespace delta::model
