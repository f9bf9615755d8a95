#include "delta/model/wrench_map.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>

namespace delta::model {

void ComputeMomentMapAbout(const RobotDescription& d, const Kinematics& k, const Eigen::Vector3d& p_C,
                           Eigen::Matrix<double, 3, Eigen::Dynamic>& M, Eigen::Matrix<double, 3, Eigen::Dynamic>* dM) {
  const int n = d.link_count();
  M.resize(3, n);
  if (dM) dM->resize(3, n);
  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    const double sigma = d.links[s].rotor.sigma();
    const Eigen::Vector3d r = k.p_CRotor_C[s] - p_C;
    M.col(i) = r.cross(k.u_C[s]) + sigma * k.u_C[s];
    if (dM) dM->col(i) = r.cross(k.du_dphi_C[s]) + sigma * k.du_dphi_C[s];
  }
}

void ComputeWrenchMap(const RobotDescription& d, const Kinematics& k, WrenchMap& Q) {
  const int n = d.link_count();
  Q.resize(6, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic> M;
  ComputeMomentMapAbout(d, k, Eigen::Vector3d::Zero(), M);
  for (int i = 0; i < n; ++i) Q.col(i) << k.u_C[static_cast<size_t>(i)], M.col(i);
}

void ComputeWrenchMapDerivative(const RobotDescription& d, const Kinematics& k, WrenchMap& dQ) {
  const int n = d.link_count();
  dQ.resize(6, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic> M, dM;
  ComputeMomentMapAbout(d, k, Eigen::Vector3d::Zero(), M, &dM);
  for (int i = 0; i < n; ++i) dQ.col(i) << k.du_dphi_C[static_cast<size_t>(i)], dM.col(i);
}

Eigen::Matrix<double, Eigen::Dynamic, 3> TorqueAllocationInverse(const WrenchMap& Q) {
  const Eigen::MatrixXd pinv = Q.completeOrthogonalDecomposition().pseudoInverse();
  return pinv.rightCols<3>();
}

}  // namespace delta::model
