// Payload analysis for object-grasping flight (paper section "Payload Analysis"): the object is
// squeezed between the two end links (tips of link 1 and link N), ideal grasp on the line
// through the object's CoG. Per shape (both joints equal), the largest object mass for which the
// flight allocation meets the wrench with the grasp reactions within thrust and joint-torque
// limits is found by bisection (allocation/grasp_payload.hpp, which the supervisor's grasp
// pre-check uses too).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "delta/allocation/grasp_payload.hpp"
#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"
#include "delta/model/grasp_geometry.hpp"

namespace delta::analysis {

namespace {

struct PayloadSweep {
  double best_kg = 0.0, best_q = 0.0, mean_ms = 0.0;
};

PayloadSweep Sweep(const model::RobotDescription& d, double grasp_mu, std::ofstream* csv) {
  const int n = d.link_count();
  allocation::FlightAllocator alloc(n);
  PayloadSweep out;
  double time_sum = 0.0;  // every check of the bisections, feasible or not
  int solve_count = 0;
  // From the links in line to the shape that closes them on a 5 cm object.
  std::string why;
  const double q_max = (*model::EqualJointsForGap(d, 0.05, &why))[0];
  for (int s = 0; s <= 40; ++s) {
    const double q = q_max * s / 40.0;
    model::Kinematics k(d);
    ComputeKinematics(d, k, Eigen::VectorXd::Constant(n - 1, q), Eigen::VectorXd::Zero(n));
    const double width = (model::LastGraspFace(d, k) - model::FirstGraspFace(d, k)).norm();
    int solves = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const double lo = allocation::MaxGraspPayloadKg(d, k, alloc, grasp_mu, &solves);
    time_sum += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    solve_count += solves;
    if (csv) *csv << q << "," << width << "," << lo << "\n";
    if (lo > out.best_kg) {
      out.best_kg = lo;
      out.best_q = q;
    }
  }
  out.mean_ms = solve_count ? time_sum / solve_count * 1e-3 : 0.0;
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
  std::printf(
      "max_payload_kg_mu1=%.3f at joints %.3f rad, grasp mu 1.0\n"
      "mean_check_ms=%.4f (one payload check: allocation and joint torques; the paper's solve 0.2413)\n",
      b.best_kg, b.best_q, a.mean_ms);
  MetricsWriter m(o.out_dir + "/metrics.json");
  m.Number("max_payload_kg", a.best_kg);
  m.Number("at_joint_rad", a.best_q);
  m.Number("grasp_mu", d.friction_mu);
  m.Number("max_payload_kg_mu1", b.best_kg);
  m.Number("mean_check_ms", a.mean_ms);
  m.Number("paper_max_payload_kg", 1.42);
  m.Number("paper_mean_solve_ms", 0.2413);
  m.Text("squeeze_model", "minimum friction grip x1.1");
  return 0;
}

}  // namespace delta::analysis
