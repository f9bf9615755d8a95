#include "delta/model/rolling_jacobian.hpp"

#include <stdexcept>
#include <string>

#include "delta/model/joint_torque.hpp"

namespace delta::model {

Eigen::Vector3d ArcCentre(const RobotDescription& d, const Kinematics& k, int link) {
  const auto& arc = d.links[static_cast<size_t>(link)].arc;
  const size_t s = static_cast<size_t>(link);
  return k.R_CL[s] * Eigen::Vector3d(arc.center_m.x(), arc.center_m.y(), 0.0) + k.p_CL_C[s];
}

RollingJacobian ComputeRollingJacobian(const RobotDescription& d, const Kinematics& k, const ContactPoint& c, int link,
                                       const Eigen::Vector3d& p_C) {
  if (!c.valid) throw std::invalid_argument("rolling Jacobian: no valid contact point");
  if (c.degenerate)
    throw std::invalid_argument(
        "rolling Jacobian: the contacting arc lies flat (its plane is horizontal), it cannot roll");
  if (link < 0 || link >= d.link_count()) {
    throw std::invalid_argument("rolling Jacobian: link " + std::to_string(link) + " out of range 0.." +
                                std::to_string(d.link_count() - 1));
  }
  RollingJacobian r;
  r.contact_link = c.link;
  r.contact_C = c.p_C;
  r.axis_C = k.R_CL[static_cast<size_t>(c.link)].col(2);
  r.J_theta = r.axis_C.cross(p_C - c.p_C);
  // Holding the contacting link instead of the baselink removes that link's own motion (as a
  // rigid body carrying p) from the point's motion.
  r.J_q = PointJacobian(d, k, link, p_C) - PointJacobian(d, k, c.link, p_C);
  return r;
}

}  // namespace delta::model
