#include "delta/estimation/cog_state.hpp"

namespace delta::estimation {

CogState CogStateFromBaselink(const PoseEstimate& x, const model::Kinematics& k) {
  const Eigen::Matrix3d R_WB = x.q_WB.toRotationMatrix();
  CogState s;
  s.p_WC = x.p_W + R_WB * k.p_BCo_B;
  s.v_WC = x.v_W + R_WB * x.w_B.cross(k.p_BCo_B);
  const Eigen::Matrix3d R_WC = R_WB * k.R_CB.transpose();
  s.q_WC = Eigen::Quaterniond(R_WC);
  s.w_C = k.R_CB * x.w_B;
  return s;
}

WorldContact ContactInWorld(const model::RobotDescription& d, model::Kinematics& gravity_aligned,
                            const Eigen::VectorXd& q, const Eigen::VectorXd& phi, const Eigen::Matrix3d& R_WB,
                            const Eigen::Vector3d& p_WC) {
  const Eigen::Vector3d rpy = model::RpyFromRotation(R_WB);
  model::ComputeKinematics(d, gravity_aligned, q, phi, rpy.x(), rpy.y());
  WorldContact c;
  c.point = model::ComputeContactPoint(d, gravity_aligned);
  const Eigen::Matrix3d R_WCg = R_WB * gravity_aligned.R_CB.transpose();
  c.p_W = p_WC + R_WCg * c.point.p_C;
  return c;
}

}  // namespace delta::estimation
