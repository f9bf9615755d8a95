// End-effector force on the ground (paper section "Analysis for Force at End-effector"):
// standing on its arcs (vertical state), the robot pushes with the tip of link N along +x or +y of
// the CoG frame; formulation (i) with the end-effector reaction as a known contact force; the
// largest force per configuration is found by bisection over shapes and rolling phases.
#include <cmath>
#include <cstdio>
#include <fstream>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"

namespace delta::analysis {

int RunEndEffectorForce(const model::RobotDescription& d, const AnalysisOptions& o) {
  const int n = d.link_count();
  allocation::GroundSlsqp slsqp(n, allocation::GroundFormulation::kFullContactForce);
  std::ofstream csv(o.out_dir + "/ee_force.csv");
  csv << "axis,q1,q2,pitch,ee_x_m,ee_y_m,ee_z_m,max_force_N\n";
  double best[2] = {0, 0};
  const Eigen::VectorXd phi_now = Eigen::VectorXd::Constant(n, M_PI / 2);
  const int nq = 6;
  for (int axis = 0; axis < 2; ++axis) {
    for (int a = 0; a < nq; ++a) {
      for (int b = 0; b < nq; ++b) {
        for (double pitch : {0.0, 0.8, 1.6, 2.4, 3.2, 4.0, 4.8, 5.6}) {
          Eigen::VectorXd q(n - 1);
          q.setConstant(d.joint.upper_rad * b / (nq - 1));
          q[0] = d.joint.upper_rad * a / (nq - 1);
          model::Kinematics k(d);
          ComputeKinematics(d, k, q, phi_now, M_PI / 2, pitch);
          const auto c = model::ComputeContactPoint(d, k);
          const Eigen::Vector3d tip =
              k.R_CL[static_cast<size_t>(n - 1)] * Eigen::Vector3d(d.links.back().length_m, 0, 0) +
              k.p_CL_C[static_cast<size_t>(n - 1)];
          if (tip.z() < c.p_C.z() + 0.05) continue;  // the tip must be off the ground
          auto feasible = [&](double force) {
            allocation::ExternalForce e{n - 1, tip, -force * Eigen::Vector3d::Unit(axis)};  // reaction of the push
            const auto p = allocation::MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), phi_now,
                                                         allocation::GroundWeights{}, true, {e});
            return slsqp.Solve(p, Eigen::VectorXd::Constant(n, 6.0), phi_now).ok;
          };
          if (!feasible(0.0)) continue;
          double lo = 0.0, hi = 80.0;
          for (int it = 0; it < 12; ++it) {
            const double mid = 0.5 * (lo + hi);
            (feasible(mid) ? lo : hi) = mid;
          }
          best[axis] = std::max(best[axis], lo);
          csv << (axis ? "y" : "x") << "," << q[0] << "," << q[n - 2] << "," << pitch << "," << tip.x() << ","
              << tip.y() << "," << tip.z() << "," << lo << "\n";
        }
      }
    }
  }
  std::printf("max_force_x_N=%.2f (paper 26.3)\nmax_force_y_N=%.2f (paper 32.9)\n", best[0], best[1]);
  MetricsWriter m(o.out_dir + "/metrics.json");
  m.Number("max_force_x_N", best[0]);
  m.Number("max_force_y_N", best[1]);
  m.Number("paper_max_force_x_N", 26.3);
  m.Number("paper_max_force_y_N", 32.9);
  return 0;
}

}  // namespace delta::analysis
