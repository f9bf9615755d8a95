// Appendix A benchmark: ground allocation for 3..7 links, formulation (i) and (ii) with SLSQP and
// the fast sequential solver, on noisy feedback moments around a standing pose; each time is the
// fastest of kRepeats identical solves.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/analysis/analyses.hpp"
#include "delta/analysis/metrics_writer.hpp"

namespace delta::analysis {

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  int success = 0, trials = 0;
  double iterations = 0;
  std::vector<double> us;
  double Mean() const {
    double s = 0;
    for (double v : us) s += v;
    return us.empty() ? 0 : s / static_cast<double>(us.size());
  }
  double Quantile(double q) const {
    if (us.empty()) return 0;
    auto v = us;
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
  }
};

// Each trial's problem is solved kRepeats times (the solvers are deterministic) and the fastest
// time kept: on this virtual machine a solve is often preempted (the same trial measured twice
// differed by up to 50 %), which would put scheduling, not the solver, into the p99.
constexpr int kRepeats = 3;

template <class F>
bool Time(Stats& s, F&& solve) {
  allocation::AllocationResult r;
  double us = INFINITY;
  for (int k = 0; k < kRepeats; ++k) {
    const auto t0 = Clock::now();
    r = solve();
    us = std::min(us, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  ++s.trials;
  if (!r.ok) return false;
  ++s.success;
  s.iterations += r.iterations;
  s.us.push_back(us);
  return true;
}

}  // namespace

namespace {

// A standing pose near vertical at a random rolling phase that the robot can hold without
// feedback (the nominal problem solves; from 6 links on the chain's own weight exceeds the joint
// servos' torque at some phases, and no solver can succeed there), at most `max_poses` drawn in
// all (`poses` counts them); returns the nominal problem's solution, the warm start.
allocation::AllocationResult DrawHoldablePose(const model::RobotDescription& d, model::Kinematics& k,
                                              const Eigen::VectorXd& phi_now, std::mt19937& rng,
                                              std::normal_distribution<double>& N,
                                              std::uniform_real_distribution<double>& U, int max_poses, int& poses,
                                              model::ContactPoint& c) {
  allocation::AllocationResult prev;
  do {
    ++poses;
    ComputeKinematics(d, k, d.standard_joint_angles_rad, phi_now, M_PI / 2 + 0.05 * N(rng), 2.0 * M_PI * U(rng));
    c = model::ComputeContactPoint(d, k);
    const auto nominal =
        allocation::MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), phi_now, allocation::GroundWeights{}, true);
    allocation::GroundAllocator warm(d.link_count());
    prev = warm.Solve(nominal, Eigen::VectorXd::Constant(d.link_count(), 3.0), phi_now);
  } while (!prev.ok && poses < max_poses);
  return prev;
}

void ReportSolver(int n, const char* name, const Stats& s, std::ofstream& csv, nlohmann::ordered_json& cases) {
  const double rate = static_cast<double>(s.success) / std::max(1, s.trials);
  const double iters = s.success ? s.iterations / s.success : 0;
  std::printf("%-6d %-22s %7.1f%% %8.1f %10.1f %10.1f\n", n, name, 100 * rate, iters, s.Mean(), s.Quantile(0.99));
  csv << n << "," << name << "," << rate << "," << iters << "," << s.Mean() << "," << s.Quantile(0.99) << "\n";
  cases.push_back({{"links", n},
                   {"solver", name},
                   {"success_rate", Rounded(rate, 6)},
                   {"mean_iterations", Rounded(iters, 6)},
                   {"mean_us", Rounded(s.Mean(), 6)},
                   {"p99_us", Rounded(s.Quantile(0.99), 6)}});
}

// The whole ground chain on demands beyond the limits (a moment of 20-80 N m in a random
// direction, standing at a holdable pose): the ticks where a pushing robot asks more than its
// rotors and the cone allow, and the chain goes through every stage down to the eased torque
// (door_open's hardest seeds). Each repeat starts as in the loop, after a good nominal command.
struct ExcessDemand {
  Stats chain;  // every trial, timed whatever the outcome
  int eased = 0, full = 0, failed = 0;
};

ExcessDemand TimeChainOnExcessDemand(const model::RobotDescription& d, unsigned seed, int trials) {
  const int n = d.link_count();
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  allocation::GroundAllocator chain(n);
  ExcessDemand e;
  int poses = 0;
  for (int t = 0; t < trials; ++t) {
    model::Kinematics k(d);
    const Eigen::VectorXd phi_now = Eigen::VectorXd::Constant(n, M_PI / 2);
    model::ContactPoint c;
    const allocation::AllocationResult prev = DrawHoldablePose(d, k, phi_now, rng, N, U, 100 * trials, poses, c);
    const Eigen::Vector3d dir(N(rng), N(rng), N(rng));
    const Eigen::Vector3d tau = (20.0 + 60.0 * U(rng)) * dir.normalized();
    const auto nominal =
        allocation::MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), phi_now, allocation::GroundWeights{}, true);
    const auto p = allocation::MakeGroundProblem(d, k, c, tau, phi_now, allocation::GroundWeights{}, true);
    allocation::AllocationResult r;
    double us = INFINITY;
    for (int rep = 0; rep < kRepeats; ++rep) {
      chain.Reset();
      chain.Solve(nominal, prev.lambda, prev.phi);  // the last good command, as in the loop
      const auto t0 = Clock::now();
      r = chain.Solve(p, prev.lambda, prev.phi);
      us = std::min(us, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    ++e.chain.trials;
    e.chain.us.push_back(us);
    e.eased += r.ok && r.stage == allocation::Stage::kEased;
    e.full += r.ok && r.stage != allocation::Stage::kEased;
    e.failed += !r.ok;
  }
  return e;
}

}  // namespace

int RunAllocBench(const model::RobotDescription& base, const AnalysisOptions& o) {
  std::ofstream csv(o.out_dir + "/alloc_bench.csv");
  csv << "links,solver,success_rate,mean_iterations,mean_us,p99_us\n";
  nlohmann::ordered_json cases = nlohmann::ordered_json::array(), feasibility = nlohmann::ordered_json::array();
  double ground3_p99 = 0, ground3_full_mean = 0, ground3_fast_mean = 0;
  std::printf("%-6s %-22s %8s %8s %10s %10s\n", "links", "solver", "success", "iter", "mean_us", "p99_us");
  for (int n = 3; n <= 7; ++n) {
    const model::RobotDescription d = n == base.link_count() ? base : model::MakeChainDescription(base, n);
    std::mt19937 rng(o.seed + static_cast<unsigned>(n));
    std::normal_distribution<double> N(0, 1);
    std::uniform_real_distribution<double> U(0, 1);
    allocation::GroundSlsqp full(n, allocation::GroundFormulation::kFullContactForce),
        sub(n, allocation::GroundFormulation::kSubstitutedContactForce);
    allocation::GroundSequentialSolver fast;
    Stats s_full, s_sub, s_fast;
    int poses = 0, unsolved = 0, fast_missed = 0;
    for (int t = 0; t < o.trials; ++t) {
      // Standing near vertical at a random rolling phase that the robot can hold without
      // feedback (the nominal problem solves; from 6 links on the chain's own weight exceeds the
      // joint servos' torque at some phases, and no solver can succeed there); the controller's
      // previous solution (the nominal problem's) is the warm start, as at 100 Hz in the loop.
      model::Kinematics k(d);
      const Eigen::VectorXd phi_now = Eigen::VectorXd::Constant(n, M_PI / 2);
      model::ContactPoint c;
      const allocation::AllocationResult prev = DrawHoldablePose(d, k, phi_now, rng, N, U, 100 * o.trials, poses, c);
      const Eigen::Vector3d noise(0.3 * N(rng), 0.3 * N(rng), 0.2 * N(rng));
      const auto p = allocation::MakeGroundProblem(d, k, c, noise, phi_now, allocation::GroundWeights{}, true);
      const bool ok_full = Time(s_full, [&] { return full.Solve(p, prev.lambda, prev.phi); });
      const bool ok_sub = Time(s_sub, [&] { return sub.Solve(p, prev.lambda, prev.phi); });
      const bool ok_fast = Time(s_fast, [&] { return fast.Solve(p, prev.lambda, prev.phi); });
      // Trials no solver solves are (very likely) beyond the actuators; the fast solver's own
      // failures are those where an SLSQP formulation succeeded.
      unsolved += !ok_full && !ok_sub && !ok_fast;
      fast_missed += (ok_full || ok_sub) && !ok_fast;
    }
    const double holdable = static_cast<double>(o.trials) / std::max(1, poses);
    const int solvable = o.trials - unsolved;
    const double fast_on_solvable = solvable > 0 ? 1.0 - static_cast<double>(fast_missed) / solvable : 0.0;
    std::printf(
        "%-6d holdable poses %.1f%%, trials no solver solves %d, fast solver on the others %.2f%% (%d missed)\n", n,
        100 * holdable, unsolved, 100 * fast_on_solvable, fast_missed);
    feasibility.push_back({{"links", n},
                           {"holdable_fraction", Rounded(holdable, 6)},
                           {"unsolved_trials", unsolved},
                           {"fast_missed", fast_missed},
                           {"fast_success_on_solvable", Rounded(fast_on_solvable, 6)}});
    for (auto [name, s] :
         {std::pair<const char*, Stats*>{"(i) slsqp", &s_full}, {"(ii) slsqp", &s_sub}, {"fast sequential", &s_fast}})
      ReportSolver(n, name, *s, csv, cases);
    if (n == 3) {
      ground3_p99 = s_fast.Quantile(0.99);
      ground3_full_mean = s_full.Mean();
      ground3_fast_mean = s_fast.Mean();
    }
  }
  const ExcessDemand excess = TimeChainOnExcessDemand(base, o.seed, o.trials);
  // Against the fast solver's p99 at 3 links in this run: how much longer the hardest ticks take.
  const double excess_p99 = excess.chain.Quantile(0.99);
  const double excess_ratio = ground3_p99 > 0 ? excess_p99 / ground3_p99 : 0;
  std::printf(
      "3      chain, demand beyond the limits: eased %d, met in full %d, failed %d; mean %.1f us, p99 %.1f us "
      "(%.1f x the fast solver's p99)\n",
      excess.eased, excess.full, excess.failed, excess.chain.Mean(), excess_p99, excess_ratio);
  {
    MetricsWriter m(o.out_dir + "/metrics.json");
    m.Value("excess_demand", nlohmann::ordered_json{{"links", base.link_count()},
                                                    {"trials", excess.chain.trials},
                                                    {"eased", excess.eased},
                                                    {"met_in_full", excess.full},
                                                    {"failed", excess.failed},
                                                    {"mean_us", Rounded(excess.chain.Mean(), 6)},
                                                    {"p99_us", Rounded(excess_p99, 6)},
                                                    {"p99_vs_fast_p99", Rounded(excess_ratio, 6)}});
    m.Number("seed", o.seed);
    m.Number("trials", o.trials);
    m.Value("cases", cases);
    m.Value("feasibility", feasibility);
    m.Number("ground3_p99_us", ground3_p99);
    m.Number("ground3_speedup_vs_formulation_i", ground3_fast_mean > 0 ? ground3_full_mean / ground3_fast_mean : 0);
  }
  std::printf("ground3_speedup_vs_formulation_i=%.2f\n",
              ground3_fast_mean > 0 ? ground3_full_mean / ground3_fast_mean : 0);
  std::printf("ground3_p99_us=%.1f\n", ground3_p99);
  return 0;
}

}  // namespace delta::analysis
