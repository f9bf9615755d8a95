// Propeller-tilt design (paper section "Design of Propeller Tilt Angle"): maximise
// w1 tau_min/lambda_max - w2 |theta|^2, tau_min the minimum feasible torque of the standard shape
// with the force cone of each vectoring rotor approximated by its circumscribed cuboid.
#include <cmath>
#include <cstdio>
#include <vector>

#include <nlopt.hpp>

#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"
#include "delta/model/kinematics.hpp"

namespace delta::analysis {

namespace {

using model::Skew;

struct TiltContext {
  model::RobotDescription d;
  model::Kinematics k;
  double w1 = 4.0, w2 = 1.0;
};

// tau_min / lambda_max for tilts theta (eqs. v_definition, fct_distance, fct_tau_min).
double MinFeasibleTorquePerThrust(TiltContext& c, const double* theta) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < c.d.link_count(); ++i) {
    const size_t s = static_cast<size_t>(i);
    const double S = std::sin(theta[i]), C = std::cos(theta[i]);
    Eigen::Matrix<double, 3, 5> U;
    U << S, 0, 0, 0, 0, 0, C, -C, 0, 0, 0, 0, 0, C, -C;
    const Eigen::Matrix3d A = Skew(c.k.p_CRotor_C[s]) + c.d.links[s].rotor.sigma() * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 3, 5> V = A * c.k.R_CL[s] * U;
    for (int j = 0; j < 5; ++j) v.push_back(V.col(j));
  }
  double best = INFINITY;
  for (size_t i = 0; i < v.size(); ++i) {
    for (size_t j = i + 1; j < v.size(); ++j) {
      Eigen::Vector3d nrm = v[i].cross(v[j]);
      const double len = nrm.norm();
      if (len < 1e-12) continue;
      nrm /= len;
      // Both orientations of the face normal bound the polytope; take the nearer face.
      double dp = 0, dm = 0;
      for (const auto& vk : v) {
        dp += std::max(0.0, nrm.dot(vk));
        dm += std::max(0.0, -nrm.dot(vk));
      }
      best = std::min({best, dp, dm});
    }
  }
  return best;
}

double Objective(unsigned n, const double* x, double*, void* data) {
  auto* c = static_cast<TiltContext*>(data);
  double th2 = 0;
  for (unsigned i = 0; i < n; ++i) th2 += x[i] * x[i];
  return c->w1 * MinFeasibleTorquePerThrust(*c, x) - c->w2 * th2;
}

}  // namespace

int RunTiltDesign(const model::RobotDescription& desc, const AnalysisOptions& o) {
  TiltContext c{desc, model::Kinematics(desc)};
  const int n = desc.link_count();
  ComputeKinematics(c.d, c.k, c.d.standard_joint_angles_rad, Eigen::VectorXd::Zero(n));
  nlopt::srand(o.seed);  // ISRES is stochastic: the seed makes the run repeatable
  nlopt::opt opt(nlopt::GN_ISRES, static_cast<unsigned>(n));
  opt.set_max_objective(&Objective, &c);
  opt.set_lower_bounds(std::vector<double>(static_cast<size_t>(n), -0.6));
  opt.set_upper_bounds(std::vector<double>(static_cast<size_t>(n), 0.6));
  opt.set_maxeval(30000);
  opt.set_population(60);
  std::vector<double> x(static_cast<size_t>(n), 0.0);
  double f = 0;
  nlopt::result code = nlopt::FAILURE;
  try {
    code = opt.optimize(x, f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tilt: ISRES stopped: %s\n", e.what());
  }
  const double lambda_max = desc.links[0].rotor.max_thrust_N;
  const double tau_min = lambda_max * MinFeasibleTorquePerThrust(c, x.data());
  std::vector<double> paper = {-0.0728, 0.179, -0.0802};
  std::vector<double> paper_theta(paper.begin(), paper.end());
  const double tau_min_paper = n == 3 ? lambda_max * MinFeasibleTorquePerThrust(c, paper_theta.data()) : 0.0;
  std::vector<double> design;
  for (const auto& l : desc.links) design.push_back(l.rotor.tilt_rad);
  std::printf("theta_opt_rad = [");
  for (int i = 0; i < n; ++i) std::printf("%s%.4f", i ? ", " : "", x[static_cast<size_t>(i)]);
  std::printf("]  (paper [-0.0728, 0.179, -0.0802])\ntau_min_Nm = %.3f  objective = %.4f  (nlopt code %d)\n", tau_min,
              f, static_cast<int>(code));
  std::printf("tau_min_Nm at the paper's tilts = %.3f\n", tau_min_paper);
  MetricsWriter m(o.out_dir + "/metrics.json");
  m.Number("seed", o.seed);
  m.Numbers("theta_opt_rad", x);
  m.Number("tau_min_Nm", tau_min);
  m.Number("objective", f);
  m.Numbers("paper_theta_rad", paper);
  m.Number("tau_min_at_paper_theta_Nm", tau_min_paper);
  if (n == 3) m.Number("objective_at_paper_theta", Objective(3, paper_theta.data(), nullptr, &c));
  m.Numbers("spin", {static_cast<double>(desc.links[0].rotor.spin), static_cast<double>(desc.links[1].rotor.spin),
                     static_cast<double>(desc.links[2].rotor.spin)});
  return 0;
}

}  // namespace delta::analysis
