#include "delta/allocation/grasp_payload.hpp"

#include "delta/model/grasp_geometry.hpp"
#include "delta/model/joint_torque.hpp"
#include "delta/model/rotor_geometry.hpp"

namespace delta::allocation {

bool GraspPayloadFeasible(const model::RobotDescription& d, const model::Kinematics& k, FlightAllocator& alloc,
                          double object_kg, double grasp_mu) {
  const int n = d.link_count();
  const Eigen::Vector3d c1 = model::FirstGraspFace(d, k), c2 = model::LastGraspFace(d, k);
  const Eigen::Vector3d e = (c2 - c1).normalized();
  const double g = d.gravity_mps2;
  const double squeeze = 1.1 * object_kg * g / (2.0 * grasp_mu);
  const Eigen::Vector3d f1 = -squeeze * e - 0.5 * object_kg * g * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d f2 = squeeze * e - 0.5 * object_kg * g * Eigen::Vector3d::UnitZ();
  Wrench w;
  w.head<3>() = Eigen::Vector3d(0, 0, k.mass_kg * g) - f1 - f2;
  w.tail<3>() = -(c1.cross(f1) + c2.cross(f2));
  alloc.Reset();
  const auto r = alloc.Solve(model::MakeRotorGeometry(d, k), w);
  if (!r.ok) return false;
  model::Kinematics kk = k;
  ComputeKinematics(d, kk, k.q, r.phi);
  model::JointTorqueMap map;
  model::ComputeJointTorqueMap(d, kk, -1, Eigen::Vector3d::Zero(), map);
  Eigen::VectorXd tau = map.gravity_Nm + map.per_thrust * r.lambda;
  tau -= model::PointJacobian(d, kk, 0, c1).transpose() * f1;
  tau -= model::PointJacobian(d, kk, n - 1, c2).transpose() * f2;
  return tau.cwiseAbs().maxCoeff() <= d.joint.stall_torque_Nm;
}

double MaxGraspPayloadKg(const model::RobotDescription& d, const model::Kinematics& k, FlightAllocator& alloc,
                         double grasp_mu, int* solves, double upper_kg) {
  int count = 1;
  double lo = 0.0, hi = upper_kg;
  if (GraspPayloadFeasible(d, k, alloc, 1e-3, grasp_mu)) {
    for (int it = 0; it < 18; ++it, ++count) {
      const double mid = 0.5 * (lo + hi);
      (GraspPayloadFeasible(d, k, alloc, mid, grasp_mu) ? lo : hi) = mid;
    }
  }
  if (solves) *solves = count;
  return lo;
}

}  // namespace delta::allocation
