// Payload analysis for object-grasping flight (paper section "Payload Analysis"): the object is
// squeezed between the two end links (tips of link 1 and link N), ideal grasp on the line
// through the object's CoG. Per shape (both joints equal), the largest object mass for which the
// flight allocation meets the wrench with the grasp reactions within thrust and joint-torque
// limits is found by bisection.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "delta/allocation/flight_allocation.hpp"
#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"
#include "delta/model/joint_torque.hpp"

namespace delta::analysis {

namespace {

struct GraspCheck {
  bool feasible = false;
  double solve_us = 0.0;
};

// The squeeze force is the smallest that holds the object by friction (with a 10 % margin): the
// paper optimises it jointly; with three rotors the flight wrench already fixes (lambda, phi), so
// the squeeze is the only freedom left and its minimum is the natural choice.
GraspCheck CheckGrasp(const model::RobotDescription& d, model::Kinematics& k, allocation::FlightAllocator& alloc,
                      double m_obj, double grasp_mu) {
  const int n = d.link_count();
  const Eigen::Vector3d c1 = k.p_CL_C[0];
  const Eigen::Vector3d c2 = k.R_CL[static_cast<size_t>(n - 1)] * Eigen::Vector3d(d.links.back().length_m, 0, 0) +
                             k.p_CL_C[static_cast<size_t>(n - 1)];
  const Eigen::Vector3d e = (c2 - c1).normalized();
  const double g = d.gravity_mps2;
  const double squeeze = 1.1 * m_obj * g / (2.0 * grasp_mu);
  const Eigen::Vector3d f1 = -squeeze * e - 0.5 * m_obj * g * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d f2 = squeeze * e - 0.5 * m_obj * g * Eigen::Vector3d::UnitZ();
  allocation::Wrench w;
  w.head<3>() = Eigen::Vector3d(0, 0, k.mass_kg * g) - f1 - f2;
  w.tail<3>() = -(c1.cross(f1) + c2.cross(f2));
  const auto geometry = model::MakeRotorGeometry(d, k);
  alloc.Reset();
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = alloc.Solve(geometry, w);
  GraspCheck out;
  out.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok) return out;
  model::Kinematics kk = k;
  ComputeKinematics(d, kk, k.q, r.phi);
  model::JointTorqueMap map;
  model::ComputeJointTorqueMap(d, kk, -1, Eigen::Vector3d::Zero(), map);
  Eigen::VectorXd tau = map.gravity_Nm + map.per_thrust * r.lambda;
  tau -= model::PointJacobian(d, kk, 0, c1).transpose() * f1;
  tau -= model::PointJacobian(d, kk, n - 1, c2).transpose() * f2;
  out.feasible = tau.cwiseAbs().maxCoeff() <= d.joint.stall_torque_Nm;
  return out;
}

struct PayloadSweep {
  double best_kg = 0.0, best_q = 0.0, mean_ms = 0.0;
};

PayloadSweep Sweep(const model::RobotDescription& d, double grasp_mu, std::ofstream* csv) {
  const int n = d.link_count();
  allocation::FlightAllocator alloc(n);
  PayloadSweep out;
  double time_sum = 0.0;
  int solves = 0;
  for (int s = 0; s <= 40; ++s) {
    const double q = 1.9 * s / 40.0;
    model::Kinematics k(d);
    ComputeKinematics(d, k, Eigen::VectorXd::Constant(n - 1, q), Eigen::VectorXd::Zero(n));
    const Eigen::Vector3d c2 = k.R_CL[static_cast<size_t>(n - 1)] * Eigen::Vector3d(d.links.back().length_m, 0, 0) +
                               k.p_CL_C[static_cast<size_t>(n - 1)];
    const double width = (c2 - k.p_CL_C[0]).norm();
    double lo = 0.0, hi = 6.0;
    if (CheckGrasp(d, k, alloc, 1e-3, grasp_mu).feasible) {
      for (int it = 0; it < 18; ++it) {
        const double mid = 0.5 * (lo + hi);
        const GraspCheck c = CheckGrasp(d, k, alloc, mid, grasp_mu);
        if (c.feasible) {
          time_sum += c.solve_us;
          ++solves;
          lo = mid;
        } else {
          hi = mid;
        }
      }
    }
    if (csv) *csv << q << "," << width << "," << lo << "\n";
    if (lo > out.best_kg) {
      out.best_kg = lo;
      out.best_q = q;
    }
  }
  out.mean_ms = solves ? time_sum / solves * 1e-3 : 0.0;
  return out;
}

}  // namespace

int RunPayload(const model::RobotDescription& d, const AnalysisOptions& o) {
  std::ofstream csv(o.out_dir + "/payload.csv");
  csv << "joint_rad,width_m,max_payload_kg\n";
  // The paper does not give the object's friction coefficient: the controller's ground mu is the
  // default, and mu = 1 is reported beside it as the sensitivity.
  const PayloadSweep a = Sweep(d, d.friction_mu, &csv);
  const PayloadSweep b = Sweep(d, 1.0, nullptr);
  std::printf("max_payload_kg=%.3f at joints %.3f rad, grasp mu %.2f (paper about 1.42)\n", a.best_kg, a.best_q,
              d.friction_mu);
  std::printf("max_payload_kg_mu1=%.3f at joints %.3f rad, grasp mu 1.0\nmean_solve_ms=%.4f (paper 0.2413)\n",
              b.best_kg, b.best_q, a.mean_ms);
  MetricsWriter m(o.out_dir + "/metrics.json");
  m.Number("max_payload_kg", a.best_kg);
  m.Number("at_joint_rad", a.best_q);
  m.Number("grasp_mu", d.friction_mu);
  m.Number("max_payload_kg_mu1", b.best_kg);
  m.Number("mean_solve_ms", a.mean_ms);
  m.Number("paper_max_payload_kg", 1.42);
  m.Number("paper_mean_solve_ms", 0.2413);
  m.Text("squeeze_model", "minimum friction grip x1.1");
  return 0;
}

}  // namespace delta::analysis
