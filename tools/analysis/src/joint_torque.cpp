// Model-based joint requirement (paper section "Model-based Requirement for Joint"): the largest
// joint torque needed over a sweep of shapes and attitudes, in flight (minimum-thrust hover,
// no contact) and on the ground (contact at c0 only; the joint-torque bound is tightened by
// bisection until the allocation becomes infeasible, per configuration).
#include <cmath>
#include <cstdio>
#include <fstream>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"
#include "delta/robot_model/joint_torque.hpp"

namespace delta::analysis {

namespace {

// Smallest joint-torque bound for which the ground allocation is still solvable.
double MinimalTorqueBound(alloc::GroundProblem p, alloc::GroundSlsqp& slsqp, const Eigen::VectorXd& l0, const Eigen::VectorXd& f0) {
  double lo = 0.0, hi = 40.0;
  p.tau_max = hi;
  auto r = slsqp.Solve(p, l0, f0);
  if (!r.ok) return NAN;
  hi = r.tau_joint.cwiseAbs().maxCoeff();
  for (int k = 0; k < 10 && hi - lo > 0.02; ++k) {
    p.tau_max = 0.5 * (lo + hi);
    const auto t = slsqp.Solve(p, r.lambda, r.phi);
    if (t.ok) hi = std::min(p.tau_max, t.tau_joint.cwiseAbs().maxCoeff() + 1e-9);
    else lo = p.tau_max;
  }
  return hi;
}

}  // namespace

int RunJointTorque(const model::RobotDescription& d, const AnalysisOptions& o) {
  const int n = d.link_count();
  std::ofstream csv(o.out_dir + "/joint_torque.csv");
  csv << "mode,q1,q2,roll,pitch,required_Nm\n";
  alloc::FlightAllocator flight(n);
  alloc::GroundSlsqp ground(n, alloc::GroundFormulation::kSubstitutedContactForce);
  double flight_max = 0, ground_max = 0;
  int flight_solved = 0, flight_total = 0, ground_solved = 0, ground_total = 0;
  const double qmax = d.joint.upper_rad;
  const int nq = 9;
  for (int a = 0; a < nq; ++a) {
    for (int b = 0; b < nq; ++b) {
      Eigen::VectorXd q(2);
      q << qmax * a / (nq - 1), qmax * b / (nq - 1);
      model::Kinematics k(d);
      // Flight: hover at several desired baselink attitudes (the CoG frame stays level).
      for (double roll : {0.0, 0.4, 0.8, 1.2, M_PI / 2}) {
        for (double pitch : {0.0, 0.5, 1.0}) {
          ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(n), roll, pitch);
          const auto g = alloc::MakeRotorGeometry(d, k);
          alloc::Wrench w;
          w << 0, 0, k.mass_kg * d.gravity_mps2, 0, 0, 0;
          flight.Reset();
          const auto r = flight.Solve(g, w);
          ++flight_total;
          if (!r.ok) continue;
          ++flight_solved;
          ComputeKinematics(d, k, q, r.phi, roll, pitch);
          model::JointTorqueMap map;
          model::ComputeJointTorqueMap(d, k, -1, Eigen::Vector3d::Zero(), map);
          const double tau = (map.gravity_Nm + map.per_thrust * r.lambda).cwiseAbs().maxCoeff();
          flight_max = std::max(flight_max, tau);
          csv << "flight," << q[0] << "," << q[1] << "," << roll << "," << pitch << "," << tau << "\n";
        }
      }
      // Ground: standing attitudes from lying (roll 0.2) to vertical, at several rolling phases.
      for (double roll : {0.2, 0.7, 1.2, M_PI / 2}) {
        for (double pitch : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
          const Eigen::VectorXd phi_now = Eigen::VectorXd::Constant(n, M_PI / 2);
          ComputeKinematics(d, k, q, phi_now, roll, pitch);
          const auto c = model::ComputeContactPoint(d, k);
          auto p = alloc::MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), phi_now, alloc::GroundWeights{}, roll > 1.37);
          ++ground_total;
          const double tau = MinimalTorqueBound(p, ground, Eigen::VectorXd::Constant(n, 5.0), phi_now);
          if (!std::isfinite(tau)) continue;
          ++ground_solved;
          ground_max = std::max(ground_max, tau);
          csv << "ground," << q[0] << "," << q[1] << "," << roll << "," << pitch << "," << tau << "\n";
        }
      }
    }
  }
  std::printf("flight_required_Nm=%.2f (paper 5.4; %d of %d configurations solved)\n", flight_max, flight_solved, flight_total);
  std::printf("ground_required_Nm=%.2f (paper 7.2; %d of %d configurations solved)\n", ground_max, ground_solved, ground_total);
  MetricsWriter m(o.out_dir + "/metrics.json");
  m.Number("flight_required_Nm", flight_max);
  m.Number("ground_required_Nm", ground_max);
  m.Number("flight_configurations_solved", flight_solved);
  m.Number("flight_configurations", flight_total);
  m.Number("ground_configurations_solved", ground_solved);
  m.Number("ground_configurations", ground_total);
  m.Number("paper_flight_required_Nm", 5.4);
  m.Number("paper_ground_required_Nm", 7.2);
  return 0;
}

}  // namespace delta::analysis
