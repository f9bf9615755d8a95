#include "delta/control/outward_range.hpp"

#include <cmath>

namespace delta::control {

bool OutwardRange::Update(bool released, const Eigen::VectorXd& phi, double dt, Eigen::VectorXd& lower,
                          Eigen::VectorXd& upper) {
  const Eigen::Index n = phi.size();
  // The winding each gimbal is on: [0, pi] shifted by the whole turns nearest its angle.
  auto winding = [&] { return Eigen::VectorXd(((phi.array() - M_PI / 2) / (2 * M_PI)).round() * (2 * M_PI)); };
  if (released) {
    // Widened on the winding the rotors are on when the release begins: inward by up to
    // `widening` on either side, never a whole turn (the cables the paper's constraint protects).
    if (!was_released_) release_base_ = winding();
    was_released_ = true;
    returning_ = false;
    lower = release_base_.array() - widening_;
    upper = release_base_.array() + M_PI + widening_;
    return true;
  }
  if (was_released_) {
    // Leaving the release: the range starts where the rotors are, on their winding.
    base_ = winding();
    lo_ = (phi - base_).cwiseMin(0.0);
    hi_ = (phi - base_).cwiseMax(M_PI);
    was_released_ = false;
  } else if (lo_.size() != n) {
    base_ = lo_ = Eigen::VectorXd::Zero(n);
    hi_ = Eigen::VectorXd::Constant(n, M_PI);
  } else {
    lo_ = (lo_.array() + rate_ * dt).min(0.0);
    hi_ = (hi_.array() - rate_ * dt).max(M_PI);
  }
  returning_ = (lo_.array() < 0.0).any() || (hi_.array() > M_PI).any();
  lower = base_ + lo_;
  upper = base_ + hi_;
  return true;
}

}  // namespace delta::control
