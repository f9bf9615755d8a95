#include "delta/control/transit_gate.hpp"

#include <algorithm>
#include <cmath>

namespace delta::control {

double TransitShare(double error_rad, double sharpness) {
  if (sharpness <= 0.0) return 1.0;
  return std::pow(std::max(0.0, std::cos(error_rad)), sharpness);
}

unsigned GateThrustInTransit(const Eigen::VectorXd& commanded_rad, const Eigen::VectorXd& measured_rad,
                             double sharpness, Eigen::VectorXd& thrust_N) {
  unsigned gated = 0;
  for (Eigen::Index i = 0; i < thrust_N.size(); ++i) {
    const double share = TransitShare(commanded_rad[i] - measured_rad[i], sharpness);
    thrust_N[i] *= share;
    if (share < 0.95) gated |= 1u << i;
  }
  return gated;
}

}  // namespace delta::control
