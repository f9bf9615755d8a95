#include <cmath>

#include <Eigen/Dense>

#include "delta/allocation/flight_allocation.hpp"

namespace delta::allocation {

const char* StageName(Stage s) {
  switch (s) {
    case Stage::kNone:
      return "none";
    case Stage::kFast:
      return "fast";
    case Stage::kSlsqp:
      return "slsqp";
    case Stage::kLinear:
      return "linear";
    case Stage::kLastGood:
      return "last_good";
    case Stage::kEased:
      return "eased";
  }
  return "?";
}

double Unwrap(double angle, double reference) { return reference + std::remainder(angle - reference, 2.0 * M_PI); }

namespace {

// Converts per-rotor plane vectors v_i = lambda_i cos(b_i) (-sin phi_i, cos phi_i) back.
void FromPlaneVectors(const model::RotorGeometry& g, const Eigen::VectorXd& v, const Eigen::VectorXd* ref_phi,
                      AllocationResult& r) {
  r.lambda.resize(g.n);
  r.phi.resize(g.n);
  for (int i = 0; i < g.n; ++i) {
    const double a = v[2 * i], b = v[2 * i + 1];
    r.lambda[i] = std::hypot(a, b) / std::cos(g.tilt_rad[i]);
    double phi = std::atan2(-a, b);
    if (ref_phi) phi = Unwrap(phi, (*ref_phi)[i]);
    r.phi[i] = phi;
  }
}

// G maps the stacked plane vectors to the wrench at the CoG when |v_i| is replaced by n_i.v_i.
// The tilt term uses n_i (unit direction of the current iterate); with zero_tilt it is dropped.
void BuildMap(const model::RotorGeometry& g, const Eigen::VectorXd& v, bool zero_tilt,
              Eigen::Matrix<double, 6, Eigen::Dynamic>& G) {
  G.resize(6, 2 * g.n);
  for (int i = 0; i < g.n; ++i) {
    const size_t s = static_cast<size_t>(i);
    Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Zero();
    B(1, 0) = 1.0;
    B(2, 1) = 1.0;
    if (!zero_tilt) {
      Eigen::Vector2d nvec(v[2 * i], v[2 * i + 1]);
      const double norm = nvec.norm();
      nvec = norm > 1e-9 ? Eigen::Vector2d(nvec / norm) : Eigen::Vector2d(0.0, 1.0);
      B.row(0) = std::tan(g.tilt_rad[i]) * nvec.transpose();
    }
    const Eigen::Matrix<double, 3, 2> F = g.R[s] * B;
    G.block<3, 2>(0, 2 * i) = F;
    G.block<3, 2>(3, 2 * i) = g.M_cog[s] * F;
  }
}

// Weighted least-norm solution of G v = w: minimises sum |v_i|^2 / cos^2 b_i = sum lambda_i^2.
Eigen::VectorXd LeastNorm(const model::RotorGeometry& g, const Eigen::Matrix<double, 6, Eigen::Dynamic>& G,
                          const Wrench& w) {
  Eigen::VectorXd winv(2 * g.n);
  for (int i = 0; i < g.n; ++i) winv[2 * i] = winv[2 * i + 1] = std::pow(std::cos(g.tilt_rad[i]), 2);
  const Eigen::MatrixXd GW = G * winv.asDiagonal();
  const Eigen::Matrix<double, 6, 6> S = GW * G.transpose();
  return GW.transpose() * S.ldlt().solve(w);
}

}  // namespace

AllocationResult SolveFlightLinear(const model::RotorGeometry& g, const Wrench& w) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> G;
  BuildMap(g, Eigen::VectorXd::Zero(2 * g.n), true, G);
  const Eigen::VectorXd v = LeastNorm(g, G, w);
  AllocationResult r;
  r.stage = Stage::kLinear;
  FromPlaneVectors(g, v, nullptr, r);
  r.iterations = 1;
  r.residual = (model::WrenchAtCog(g, r.lambda, r.phi) - w).norm();
  return r;
}

AllocationResult SolveFlightSequential(const model::RotorGeometry& g, const Wrench& w,
                                       const Eigen::VectorXd* warm_lambda, const Eigen::VectorXd* warm_phi,
                                       const SequentialOptions& o) {
  AllocationResult r;
  r.stage = Stage::kFast;
  Eigen::VectorXd v(2 * g.n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> G;
  if (warm_phi && warm_lambda) {
    for (int i = 0; i < g.n; ++i) {
      const double rho = std::max((*warm_lambda)[i], 1e-3) * std::cos(g.tilt_rad[i]);
      v[2 * i] = -rho * std::sin((*warm_phi)[i]);
      v[2 * i + 1] = rho * std::cos((*warm_phi)[i]);
    }
  } else {
    BuildMap(g, v, true, G);
    v = LeastNorm(g, G, w);
  }
  for (int it = 1; it <= o.max_iterations; ++it) {
    BuildMap(g, v, false, G);
    const Eigen::VectorXd next = LeastNorm(g, G, w);
    const double step = (next - v).norm();
    v = next;
    r.iterations = it;
    if (step < 1e-12 * (1.0 + v.norm())) break;
  }
  FromPlaneVectors(g, v, warm_phi, r);
  r.residual = (model::WrenchAtCog(g, r.lambda, r.phi) - w).norm();
  if (!std::isfinite(r.residual) || r.residual > o.tolerance * (1.0 + w.norm())) {
    r.reason = "sequential solve did not converge (residual " + std::to_string(r.residual) + ")";
    return r;
  }
  for (int i = 0; i < g.n; ++i) {
    if (r.lambda[i] > g.max_thrust_N[i]) r.saturated_mask |= 1u << i;
    if (r.phi[i] < g.phi_lower || r.phi[i] > g.phi_upper) {
      r.reason = "vectoring angle of rotor " + std::to_string(i) + " outside its range";
      return r;
    }
  }
  if (r.saturated_mask) {
    r.reason = "thrust bound active (mask " + std::to_string(r.saturated_mask) + ")";
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace delta::allocation
