#include "delta/model/end_effector.hpp"

#include <cmath>

namespace delta::model {

Eigen::Vector3d EndEffectorL(const RobotDescription& d, int link) {
  const LinkSpec& l = d.links[static_cast<size_t>(link)];
  // Link 1's joint is at x = length (its free end at the origin), the last link's at the origin.
  const Eigen::Vector2d joint(link == 0 ? l.length_m : 0.0, 0.0);
  // An arc point at angle a (the ArcSpec convention: turned by pi).
  auto arc_point = [&](double a) {
    return Eigen::Vector2d(l.arc.center_m - l.arc.radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
  };
  const Eigen::Vector2d a = arc_point(l.arc.start_rad), b = arc_point(l.arc.end_rad);
  const Eigen::Vector2d far = (a - joint).norm() > (b - joint).norm() ? a : b;
  return {far.x(), far.y(), 0.0};
}

Eigen::Vector3d MagnetPointC(const RobotDescription& d, const Kinematics& k) {
  if (d.magnet_link < 0) return Eigen::Vector3d::Constant(NAN);
  const size_t l = static_cast<size_t>(d.magnet_link);
  return k.R_CL[l] * EndEffectorL(d, d.magnet_link) + k.p_CL_C[l];
}

}  // namespace delta::model
