#include "delta/ground_control/pivot_roll.hpp"

#include <cmath>

namespace delta::ground {

double PivotRoll(double measured_roll_rad, double commanded_roll_rad, double commanded_rate_radps, double flat_rad) {
  if (std::abs(measured_roll_rad) >= flat_rad) return measured_roll_rad;
  double side = 1.0;
  if (std::abs(commanded_roll_rad) >= flat_rad) {
    side = std::copysign(1.0, commanded_roll_rad);
  } else if (commanded_rate_radps != 0.0) {
    side = std::copysign(1.0, commanded_rate_radps);
  }
  return side * flat_rad;
}

}  // namespace delta::ground
