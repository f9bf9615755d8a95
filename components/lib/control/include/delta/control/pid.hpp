#pragma once
// PID on a 3-vector with per-axis gains, integral and output limits (as the original controller's
// limit_i / limit_sum); dt comes from the caller (the executor tick).
#include <Eigen/Core>

namespace delta::control {

struct PidGains {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), i = Eigen::Vector3d::Zero(), d = Eigen::Vector3d::Zero();
  Eigen::Vector3d i_limit = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d out_limit = Eigen::Vector3d::Constant(1e9);
};

class Pid3 {
 public:
  // u = P e + I int(e) + D de, each axis clamped; `integrate` false freezes the integral (e.g. on
  // the ground before take-off).
  Eigen::Vector3d Update(const PidGains& g, const Eigen::Vector3d& e, const Eigen::Vector3d& de, double dt,
                         bool integrate = true) {
    if (integrate) integral_ = (integral_ + e * dt).cwiseMax(-g.i_limit).cwiseMin(g.i_limit);
    const Eigen::Vector3d u = g.p.cwiseProduct(e) + g.i.cwiseProduct(integral_) + g.d.cwiseProduct(de);
    return u.cwiseMax(-g.out_limit).cwiseMin(g.out_limit);
  }
  void Reset() { integral_.setZero(); }
  // The integral gains change from `from` to `to` without a step in the output (bumpless) on the
  // axes where both are nonzero; an axis that had none keeps its state.
  void RescaleIntegral(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
    for (int k = 0; k < 3; ++k)
      if (from[k] != 0.0 && to[k] != 0.0) integral_[k] *= from[k] / to[k];
  }
  // One axis's state times `factor` (bled off by a rule outside the law).
  void ScaleIntegralAxis(int k, double factor) { integral_[k] *= factor; }
  const Eigen::Vector3d& integral() const { return integral_; }

 private:
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

}  // namespace delta::control
