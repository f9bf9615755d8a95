// Whole-body IK benchmark (delta analyze ik-bench): random reachable end-effector targets over
// standing shapes of the 3-link robot, with link 1 and with link 3 on the ground, solved by the
// hand-written damped least squares (GroundIk::Solve) and by its NLopt SLSQP reference from the
// same start. "cold": from the wheel shape on mid-arc; "warm": from a reachable state, a target
// 5 mm away (the in-loop case: teleop at 0.5 m/s and 100 Hz). Each time is the fastest of
// kRepeats identical solves (the solvers are deterministic; see alloc_bench.cpp for why).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>

#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"
#include "delta/ik/ground_ik.hpp"
#include "delta/ik/ground_ik_slsqp.hpp"

namespace delta::analysis {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kRepeats = 3;

struct Series {
  int trials = 0, success = 0;
  double iterations = 0;
  std::vector<double> us;
  double Quantile(double q) const {
    if (us.empty()) return 0;
    auto v = us;
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
  }
  void Add(const ik::GroundIkResult& r, double us_) {
    ++trials;
    success += r.ok ? 1 : 0;
    iterations += r.iterations;
    us.push_back(us_);
  }
};

template <class F>
ik::GroundIkResult Timed(F&& solve, double& us) {
  ik::GroundIkResult r;
  us = INFINITY;
  for (int k = 0; k < kRepeats; ++k) {
    const auto t0 = Clock::now();
    r = solve();
    us = std::min(us, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  return r;
}

ik::GroundIkState DrawReachable(const ik::GroundIk& ik, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd lo, hi;
  ik.Bounds(lo, hi);
  for (;;) {
    ik::GroundIkState s{lo[0] + (hi[0] - lo[0]) * u(rng), Eigen::VectorXd(lo.size() - 1)};
    for (Eigen::Index j = 0; j < s.q.size(); ++j) s.q[j] = lo[j + 1] + (hi[j + 1] - lo[j + 1]) * u(rng);
    if (ik.CheckState(s).empty()) return s;
  }
}

void Print(const char* name, const Series& s) {
  std::printf("%-28s %8.1f%% %8.1f %10.1f %10.1f\n", name, 100.0 * s.success / std::max(1, s.trials),
              s.iterations / std::max(1, s.trials), s.Quantile(0.5), s.Quantile(0.99));
}

}  // namespace

int RunIkBench(const model::RobotDescription& d, const AnalysisOptions& o) {
  const ik::PlanarChain chain(d);
  Series cold, warm, cold_ref;
  std::ofstream csv(o.out_dir + "/ik_bench.csv");
  csv << "contact_link,case,target_x_m,target_z_m,ok,iterations,us,slsqp_ok,slsqp_us\n";
  std::mt19937 rng(o.seed);
  for (const int contact : {0, d.link_count() - 1}) {
    const ik::GroundIk ik(chain, contact, d.link_count() - 1 - contact);
    const ik::GroundIkState wheel{0.0, d.standard_joint_angles_rad};
    for (int t = 0; t < o.trials / 2; ++t) {
      const Eigen::Vector2d target = ik.EndEffector(DrawReachable(ik, rng));
      double us = 0, ref_us = 0;
      const auto r = Timed([&] { return ik.Solve(wheel, target); }, us);
      const auto ref = Timed([&] { return ik::SolveGroundIkSlsqp(ik, wheel, target); }, ref_us);
      cold.Add(r, us);
      cold_ref.Add(ref, ref_us);
      csv << contact + 1 << ",cold," << target.x() << "," << target.y() << "," << r.ok << "," << r.iterations << ","
          << us << "," << ref.ok << "," << ref_us << "\n";
      const ik::GroundIkState from = DrawReachable(ik, rng);
      const Eigen::Vector2d near = ik.EndEffector(from) + Eigen::Vector2d(0.003, 0.004);
      const auto w = Timed([&] { return ik.Solve(from, near); }, us);
      warm.Add(w, us);
      csv << contact + 1 << ",warm," << near.x() << "," << near.y() << "," << w.ok << "," << w.iterations << "," << us
          << ",,\n";
    }
  }
  std::printf("%-28s %9s %8s %10s %10s\n", "case (3 links)", "success", "iter", "p50_us", "p99_us");
  Print("cold, damped least squares", cold);
  Print("cold, NLopt SLSQP reference", cold_ref);
  Print("warm (5 mm), damped LS", warm);
  const double speedup = cold_ref.Quantile(0.5) / std::max(1e-9, cold.Quantile(0.5));
  std::printf("p50 speed-up over the SLSQP reference: %.1fx (same run, same targets)\n", speedup);
  MetricsWriter m(o.out_dir + "/metrics.json");
  m.Number("trials", cold.trials);
  m.Number("ik3_success", static_cast<double>(cold.success) / std::max(1, cold.trials));
  m.Number("ik3_mean_iterations", cold.iterations / std::max(1, cold.trials));
  m.Number("ik3_p50_us", cold.Quantile(0.5));
  m.Number("ik3_p99_us", cold.Quantile(0.99));
  m.Number("ik3_warm_success", static_cast<double>(warm.success) / std::max(1, warm.trials));
  m.Number("ik3_warm_p99_us", warm.Quantile(0.99));
  m.Number("ik3_warm_mean_iterations", warm.iterations / std::max(1, warm.trials));
  m.Number("slsqp_success", static_cast<double>(cold_ref.success) / std::max(1, cold_ref.trials));
  m.Number("slsqp_p50_us", cold_ref.Quantile(0.5));
  m.Number("speedup_p50_vs_slsqp", speedup);
  std::printf("ik3_p99_us=%.1f\nik3_success=%.4f\n", cold.Quantile(0.99),
              static_cast<double>(cold.success) / std::max(1, cold.trials));
  return cold.success == cold.trials ? 0 : 1;
}

}  // namespace delta::analysis
