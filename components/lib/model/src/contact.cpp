#include "delta/model/contact.hpp"

#include <cmath>

namespace delta::model {

Eigen::Vector3d ArcPoint(const RobotDescription& d, const Kinematics& k, int link, double angle) {
  const auto& arc = d.links[static_cast<size_t>(link)].arc;
  // The arc frame is the link frame rotated by pi about z: (cos a, sin a) -> (-cos a, -sin a).
  const Eigen::Vector3d p_L(arc.center_m.x() - arc.radius_m * std::cos(angle),
                            arc.center_m.y() - arc.radius_m * std::sin(angle), 0.0);
  return k.R_CL[static_cast<size_t>(link)] * p_L + k.p_CL_C[static_cast<size_t>(link)];
}

ContactPoint ComputeContactPoint(const RobotDescription& d, const Kinematics& k) {
  ContactPoint best;
  double best_z = 0.0;
  for (int i = 0; i < d.link_count(); ++i) {
    const auto& arc = d.links[static_cast<size_t>(i)].arc;
    const Eigen::Matrix3d& R = k.R_CL[static_cast<size_t>(i)];
    // z(a) = const - r (X_z cos a + Y_z sin a): lowest where (cos a, sin a) is along (X_z, Y_z).
    const double xz = R(2, 0), yz = R(2, 1);
    const double amp = std::hypot(xz, yz);
    const bool flat = amp < 1e-9;
    double a = 0.5 * (arc.start_rad + arc.end_rad);
    if (!flat) {
      a = std::atan2(yz, xz);
      // Bring the unconstrained minimiser into the arc's angular window, else take the lower end.
      const double mid = 0.5 * (arc.start_rad + arc.end_rad);
      a = mid + std::remainder(a - mid, 2.0 * M_PI);
      if (a < arc.start_rad || a > arc.end_rad) {
        const double z0 = ArcPoint(d, k, i, arc.start_rad).z();
        const double z1 = ArcPoint(d, k, i, arc.end_rad).z();
        a = z0 <= z1 ? arc.start_rad : arc.end_rad;
      }
    }
    const Eigen::Vector3d p = ArcPoint(d, k, i, a);
    // Ties (e.g. the standard shape lying flat) go to the lowest link index, deterministically.
    if (!best.valid || p.z() < best_z - 1e-12) {
      best.valid = true;
      best.link = i;
      best.arc_angle_rad = a;
      best.p_C = p;
      best.degenerate = flat;
      best_z = p.z();
    }
  }
  return best;
}

}  // namespace delta::model
