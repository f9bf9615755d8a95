// Model-based joint requirement (paper section "Model-based Requirement for Joint"): the largest
// joint torque needed over a sweep of shapes and attitudes, in flight (minimum-thrust hover,
// no contact) and on the ground (contact at c0 only; the joint-torque bound is tightened by
// bisection until the allocation becomes infeasible, per configuration).
#include "delta/model/joint_torque.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <vector>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"

namespace delta::analysis {

namespace {

// Smallest joint-torque bound for which the ground allocation is still solvable. SLSQP is local:
// from one start it can keep a high-torque optimum and call every tighter bound unsolvable (one
// shape read 9.76 N m from (5 N, pi/2) that other starts solve within 0.6-2 N m), so a bound
// counts as solvable if the last solution or any of a few fixed starts (seeded, so the figure is
// reproducible) solves it.
double MinimalTorqueBound(allocation::GroundProblem p, allocation::GroundSlsqp& slsqp, const Eigen::VectorXd& l0,
                          const Eigen::VectorXd& f0) {
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> starts{{l0, f0}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  const double phi_lo = p.vertical ? 0.05 : -M_PI, phi_hi = p.vertical ? M_PI - 0.05 : M_PI;
  for (int s = 0; s < 4; ++s) {
    Eigen::VectorXd l(p.n), f(p.n);
    for (int i = 0; i < p.n; ++i) {
      l[i] = p.g.max_thrust_N[i] * U(rng);
      f[i] = phi_lo + (phi_hi - phi_lo) * U(rng);
    }
    starts.emplace_back(l, f);
  }
  std::optional<allocation::AllocationResult> last;
  auto solvable = [&]() {
    if (last) {
      auto t = slsqp.Solve(p, last->lambda, last->phi);
      if (t.ok) return last = t, true;
    }
    for (const auto& [l, f] : starts) {
      auto t = slsqp.Solve(p, l, f);
      if (t.ok) return last = t, true;
    }
    return false;
  };
  double lo = 0.0;
  p.tau_max = 40.0;
  if (!solvable()) return NAN;
  double hi = last->tau_joint.cwiseAbs().maxCoeff();
  for (int k = 0; k < 10 && hi - lo > 0.02; ++k) {
    p.tau_max = 0.5 * (lo + hi);
    if (solvable())
      hi = std::min(p.tau_max, last->tau_joint.cwiseAbs().maxCoeff() + 1e-9);
    else
      lo = p.tau_max;
  }
  return hi;
}

}  // namespace

int RunJointTorque(const model::RobotDescription& d, const AnalysisOptions& o) {
  const int n = d.link_count();
  std::ofstream csv(o.out_dir + "/joint_torque.csv");
  csv << "mode,q1,q2,roll,pitch,required_Nm\n";
  allocation::FlightAllocator flight(n);
  allocation::GroundSlsqp ground(n, allocation::GroundFormulation::kSubstitutedContactForce);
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
          const auto g = model::MakeRotorGeometry(d, k);
          allocation::Wrench w;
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
          auto p = allocation::MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), phi_now, allocation::GroundWeights{},
                                                 roll > 1.37);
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
  std::printf("flight_required_Nm=%.2f (paper 5.4; %d of %d configurations solved)\n", flight_max, flight_solved,
              flight_total);
  std::printf("ground_required_Nm=%.2f (paper 7.2; %d of %d configurations solved)\n", ground_max, ground_solved,
              ground_total);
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
