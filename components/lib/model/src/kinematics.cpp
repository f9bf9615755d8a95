#include "delta/model/kinematics.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace delta::model {

namespace {

void CheckSize(const char* what, Eigen::Index got, Eigen::Index expected) {
  if (got != expected) {
    throw std::invalid_argument(std::string(what) + ": expected size " + std::to_string(expected) + ", got " +
                                std::to_string(got));
  }
}

}  // namespace

Kinematics::Kinematics(const RobotDescription& d) {
  const size_t n = static_cast<size_t>(d.link_count());
  q = Eigen::VectorXd::Zero(d.joint_count());
  phi = Eigen::VectorXd::Zero(d.link_count());
  X_BL.resize(n);
  R_CL.resize(n);
  p_CL_C.resize(n);
  p_CRotor_C.resize(n);
  u_C.resize(n);
  du_dphi_C.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& l = d.links[i];
    body_link.push_back(static_cast<int>(i));
    body_mass_kg.push_back(l.body.mass_kg);
    body_link.push_back(static_cast<int>(i));
    body_mass_kg.push_back(l.gimbal.mass_kg);
    for (const auto& b : l.extra_bodies) {
      body_link.push_back(static_cast<int>(i));
      body_mass_kg.push_back(b.mass_kg);
    }
  }
  p_CBodyCom_C.resize(body_link.size());
}

Eigen::Vector3d RotorDirectionInLink(double tilt, double phi) {
  return {std::sin(tilt), -std::sin(phi) * std::cos(tilt), std::cos(phi) * std::cos(tilt)};
}

Eigen::Vector3d RotorDirectionDerivative(double tilt, double phi) {
  return {0.0, -std::cos(phi) * std::cos(tilt), -std::sin(phi) * std::cos(tilt)};
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                         std::atan2(R(1, 0), R(0, 0)));
}

Eigen::Vector2d StandingPitchYaw(const Eigen::Matrix3d& R_WB) {
  const Eigen::Vector3d n = R_WB.col(2);  // the links' plane normal: Rz(yaw) (0, -1, 0)
  const double yaw = std::atan2(n.x(), -n.y());
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_WB *
                             Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return {std::atan2(Ry(0, 2), Ry(0, 0)), yaw};
}

void ComputeKinematics(const RobotDescription& d, Kinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& phi,
                       double roll_des, double pitch_des) {
  ComputeKinematics(
      d, k, q, phi,
      (Eigen::AngleAxisd(pitch_des, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll_des, Eigen::Vector3d::UnitX()))
          .toRotationMatrix());
  k.roll_des = roll_des;
  k.pitch_des = pitch_des;
}

void ComputeKinematics(const RobotDescription& d, Kinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& phi,
                       const Eigen::Matrix3d& R_CB) {
  const int n = d.link_count();
  CheckSize("ComputeKinematics: joint angles q", q.size(), d.joint_count());
  CheckSize("ComputeKinematics: vectoring angles phi", phi.size(), n);
  k.q = q;
  k.phi = phi;
  k.roll_des = k.pitch_des = std::numeric_limits<double>::quiet_NaN();
  // Chain: X_{L_{i+1}} = X_{L_i} * Trans(length_i, 0, 0) * Rz(q_i), expressed from the baselink.
  const int b = d.baselink;
  k.X_BL[static_cast<size_t>(b)] = Eigen::Isometry3d::Identity();
  for (int i = b; i + 1 < n; ++i) {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translate(Eigen::Vector3d(d.links[static_cast<size_t>(i)].length_m, 0, 0));
    step.rotate(Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()));
    k.X_BL[static_cast<size_t>(i + 1)] = k.X_BL[static_cast<size_t>(i)] * step;
  }
  for (int i = b; i > 0; --i) {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translate(Eigen::Vector3d(d.links[static_cast<size_t>(i - 1)].length_m, 0, 0));
    step.rotate(Eigen::AngleAxisd(q[i - 1], Eigen::Vector3d::UnitZ()));
    k.X_BL[static_cast<size_t>(i - 1)] = k.X_BL[static_cast<size_t>(i)] * step.inverse();
  }
  // Mass properties in {B}.
  k.mass_kg = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  // The gimbal turns about the link's x axis at the rotor station: its centre of mass (0.01 m off
  // the axis on DELTA) moves with phi, which shifts the CoG by ~0.15 mm at hover vectoring angles;
  // enough to leave a steady pitch torque error of ~5 mNm if ignored.
  auto gimbal_in_link = [&](int i) {
    const auto& l = d.links[static_cast<size_t>(i)];
    const Eigen::Vector3d axis_point(l.rotor.x_m, 0, 0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(phi[i], Eigen::Vector3d::UnitX()).toRotationMatrix();
    RigidBody g = l.gimbal;
    g.com_m = axis_point + R * (l.gimbal.com_m - axis_point);
    g.inertia_kgm2 = R * l.gimbal.inertia_kgm2 * R.transpose();
    return g;
  };
  auto for_each_body = [&](auto&& fn) {
    size_t idx = 0;
    for (int i = 0; i < n; ++i) {
      const auto& l = d.links[static_cast<size_t>(i)];
      fn(idx++, i, l.body);
      fn(idx++, i, gimbal_in_link(i));
      for (const auto& e : l.extra_bodies) fn(idx++, i, e);
    }
  };
  for_each_body([&](size_t, int i, const RigidBody& body) {
    k.mass_kg += body.mass_kg;
    first_moment += body.mass_kg * (k.X_BL[static_cast<size_t>(i)] * body.com_m);
  });
  k.p_BCo_B = first_moment / k.mass_kg;
  k.R_CB = R_CB;
  k.I_C.setZero();
  for_each_body([&](size_t idx, int i, const RigidBody& body) {
    const Eigen::Matrix3d R_CLi = k.R_CB * k.X_BL[static_cast<size_t>(i)].linear();
    const Eigen::Vector3d p = k.R_CB * (k.X_BL[static_cast<size_t>(i)] * body.com_m - k.p_BCo_B);
    k.p_CBodyCom_C[idx] = p;
    // Parallel-axis theorem: I + m (|p|^2 E - p p^T).
    k.I_C += R_CLi * body.inertia_kgm2 * R_CLi.transpose() +
             body.mass_kg * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
  });
  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    const auto& r = d.links[s].rotor;
    k.R_CL[s] = k.R_CB * k.X_BL[s].linear();
    k.p_CL_C[s] = k.R_CB * (k.X_BL[s].translation() - k.p_BCo_B);
    k.p_CRotor_C[s] = k.R_CB * (k.X_BL[s] * Eigen::Vector3d(r.x_m, 0, 0) - k.p_BCo_B);
    k.u_C[s] = k.R_CL[s] * RotorDirectionInLink(r.tilt_rad, phi[i]);
    k.du_dphi_C[s] = k.R_CL[s] * RotorDirectionDerivative(r.tilt_rad, phi[i]);
  }
}

}  // namespace delta::model
