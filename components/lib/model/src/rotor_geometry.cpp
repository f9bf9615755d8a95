#include "delta/model/rotor_geometry.hpp"

#include <cmath>

namespace delta::model {

namespace {
using model::Skew;
}  // namespace

Eigen::Vector3d RotorGeometry::Dir(double tilt, double phi) { return model::RotorDirectionInLink(tilt, phi); }
Eigen::Vector3d RotorGeometry::DirDerivative(double tilt, double phi) {
  return model::RotorDirectionDerivative(tilt, phi);
}

RotorGeometry MakeRotorGeometry(const model::RobotDescription& d, const model::Kinematics& k,
                                const Eigen::Vector3d& p_ref_C) {
  RotorGeometry g;
  g.n = d.link_count();
  g.tilt_rad.resize(g.n);
  g.max_thrust_N.resize(g.n);
  for (int i = 0; i < g.n; ++i) {
    const size_t s = static_cast<size_t>(i);
    const auto& r = d.links[s].rotor;
    g.R.push_back(k.R_CL[s]);
    g.M.push_back(Skew(k.p_CRotor_C[s] - p_ref_C) + r.sigma() * Eigen::Matrix3d::Identity());
    g.M_cog.push_back(Skew(k.p_CRotor_C[s]) + r.sigma() * Eigen::Matrix3d::Identity());
    g.tilt_rad[i] = r.tilt_rad;
    g.max_thrust_N[i] = r.max_thrust_N;
  }
  g.phi_lower = d.vectoring.lower_rad;
  g.phi_upper = d.vectoring.upper_rad;
  return g;
}

Eigen::Vector3d TotalForce(const RotorGeometry& g, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int i = 0; i < g.n; ++i)
    f += lambda[i] * (g.R[static_cast<size_t>(i)] * RotorGeometry::Dir(g.tilt_rad[i], phi[i]));
  return f;
}

Eigen::Matrix<double, 6, 1> WrenchAtCog(const RotorGeometry& g, const Eigen::VectorXd& lambda,
                                        const Eigen::VectorXd& phi) {
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < g.n; ++i) {
    const size_t s = static_cast<size_t>(i);
    const Eigen::Vector3d f = lambda[i] * (g.R[s] * RotorGeometry::Dir(g.tilt_rad[i], phi[i]));
    w.head<3>() += f;
    w.tail<3>() += g.M_cog[s] * f;
  }
  return w;
}

Eigen::Vector3d MomentAboutReference(const RotorGeometry& g, const Eigen::VectorXd& lambda,
                                     const Eigen::VectorXd& phi) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int i = 0; i < g.n; ++i) {
    const size_t s = static_cast<size_t>(i);
    m += g.M[s] * (lambda[i] * (g.R[s] * RotorGeometry::Dir(g.tilt_rad[i], phi[i])));
  }
  return m;
}

}  // namespace delta::model
