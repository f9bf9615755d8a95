#include "delta/model/exerted_force.hpp"

#include <Eigen/Geometry>

namespace delta::model {

ExertedForce EstimateExertedForce(const RotorGeometry& about_contact, const Eigen::VectorXd& thrust_N,
                                  const Eigen::VectorXd& phi, const Eigen::Vector3d& p_contact_C,
                                  const Eigen::Vector3d& p_point_C, const Eigen::Vector3d& weight_C) {
  // The moment the reaction at p_e has to supply: r x F_on_robot = b.
  const Eigen::Vector3d b = -(MomentAboutReference(about_contact, thrust_N, phi) + (-p_contact_C).cross(weight_C));
  const Eigen::Vector3d r = p_point_C - p_contact_C;
  const double r2 = r.squaredNorm();
  ExertedForce e;
  if (r2 < 1e-12) {
    e.unexplained_Nm = b.norm();
    return e;
  }
  // The least-squares solution of r x F = b is b x r / |r|^2 (r x (b x r) = b |r|^2 for b
  // perpendicular to r); what the robot exerts is the reaction's opposite.
  e.force_C = -b.cross(r) / r2;
  e.unexplained_Nm = b.dot(r) / std::sqrt(r2);
  return e;
}

}  // namespace delta::model
