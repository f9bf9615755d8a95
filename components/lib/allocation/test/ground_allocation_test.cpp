#include "delta/allocation/ground_allocation.hpp"

#include <optional>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_fixture.hpp"
#include "test_domain.hpp"

namespace delta::allocation {
namespace {

// A standing-up / rolling pose whose target moment is feasible by construction: it is the moment
// of random thrusts and angles (within limits) that satisfy friction, lift-off and joint limits.
GroundProblem RandomGroundCase(const model::RobotDescription& d, std::mt19937& rng, bool vertical,
                               Eigen::VectorXd* phi_now) {
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 1);
  for (;;) {
    model::Kinematics k(d);
    const double roll = vertical ? M_PI / 2 + 0.1 * N(rng) : 0.2 + (M_PI / 2 - 0.2) * U(rng);
    const double pitch = 2.0 * M_PI * U(rng);
    *phi_now = Eigen::VectorXd::Constant(d.link_count(), vertical ? M_PI / 2 : 0.3);
    ComputeKinematics(d, k, d.standard_joint_angles_rad, *phi_now, roll, pitch);
    const auto c = model::ComputeContactPoint(d, k);
    const auto probe = MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), *phi_now, GroundWeights{}, vertical);
    Eigen::VectorXd lambda(d.link_count()), phi(d.link_count());
    for (int i = 0; i < d.link_count(); ++i) {
      lambda[i] = 12.0 * U(rng);
      phi[i] = vertical ? 0.2 + 2.7 * U(rng) : -1.5 + 3.0 * U(rng);
    }
    const Eigen::Vector3d fc = SubstitutedContactForce(probe, lambda, phi);
    const Eigen::Vector3d tau_des = model::WrenchAtCog(probe.g, lambda, phi).tail<3>() + c.p_C.cross(fc);
    const auto p = MakeGroundProblem(d, k, c, tau_des, *phi_now, GroundWeights{}, vertical);
    if (CheckGroundSolution(p, lambda, phi).max_violation == 0.0) return p;
  }
}

TEST(GroundAllocationTest, ChainOutputsAlwaysRespectFrictionLiftOffAndLimits) {
  std::mt19937 rng(21);
  int ok = 0, total = 0, fast = 0;
  for (bool vertical : {false, true}) {
    for (int t = 0; t < 300; ++t) {
      Eigen::VectorXd phi_now;
      const auto p = RandomGroundCase(::delta::testing::DeltaRobot(), rng, vertical, &phi_now);
      GroundAllocator chain(3);
      const auto r = chain.Solve(p, Eigen::VectorXd::Constant(3, 8.0), phi_now);
      ++total;
      if (!r.ok) continue;
      const auto c = CheckGroundSolution(p, r.lambda, r.phi);
      EXPECT_LT(c.max_violation, 1e-7);
      // An eased command meets part of the moment (SolveWithLessTorque): within every limit, but
      // not a solution of this problem.
      if (r.torque_scale < 1.0) continue;
      ++ok;
      fast += r.stage == Stage::kFast ? 1 : 0;
      EXPECT_LT(c.moment_residual, 1e-7);
      EXPECT_LE(c.friction_ratio, p.mu + 1e-9);
      EXPECT_GE(r.contact_force.z(), p.lift_margin_N - 1e-9);
      if (vertical) {
        EXPECT_GE(r.phi.minCoeff(), -1e-12);
        EXPECT_LE(r.phi.maxCoeff(), M_PI + 1e-12);
      }
    }
  }
  EXPECT_GE(ok, total * 99 / 100) << ok << " of " << total;
  // The fast stage takes the large majority; the rest is SLSQP's (see the allocation README).
  EXPECT_GE(fast, total * 3 / 4) << fast << " of " << total;
}

// Appendix A's trial: a standing pose near vertical at a random rolling phase, the solution of
// its nominal problem (the warm start, as the previous command at 100 Hz) and a noisy feedback
// moment. None when the nominal problem has no solution (the pose cannot be held).
struct NoisyStandingTrial {
  GroundProblem p;
  AllocationResult prev;
};
std::optional<NoisyStandingTrial> MakeNoisyStandingTrial(const model::RobotDescription& d, std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  const int n = d.link_count();
  model::Kinematics k(d);
  const Eigen::VectorXd phi_now = Eigen::VectorXd::Constant(n, M_PI / 2);
  ComputeKinematics(d, k, d.standard_joint_angles_rad, phi_now, M_PI / 2 + 0.05 * N(rng), 2.0 * M_PI * U(rng));
  const auto c = model::ComputeContactPoint(d, k);
  GroundAllocator warm(n);
  NoisyStandingTrial t;
  t.prev = warm.Solve(MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), phi_now, GroundWeights{}, true),
                      Eigen::VectorXd::Constant(n, 3.0), phi_now);
  if (!t.prev.ok) return std::nullopt;
  t.p = MakeGroundProblem(d, k, c, Eigen::Vector3d(0.3 * N(rng), 0.3 * N(rng), 0.2 * N(rng)), phi_now, GroundWeights{},
                          true);
  return t;
}

// On those trials the fast solver converges in few iterations, also where a rotor fades to
// zero thrust while its vectoring angle swings (a convexified Hessian once needed 25 iterations
// there), and reaches an optimum at least as good as SLSQP's.
TEST(GroundAllocationTest, FastSolverConvergesQuicklyOnNoisyStandingTrials) {
  const auto& d = ::delta::testing::DeltaRobot();
  std::mt19937 rng(7);
  GroundSlsqp reference(3, GroundFormulation::kSubstitutedContactForce);
  int trials = 0, solvable = 0, ok = 0, slow = 0, iterations = 0, compared = 0, as_good = 0;
  while (trials < 200) {
    const auto trial = MakeNoisyStandingTrial(d, rng);
    if (!trial) continue;
    ++trials;
    const auto& [p, prev] = *trial;
    const auto r = SolveGroundSequential(p, prev.lambda, prev.phi);
    const auto s = reference.Solve(p, prev.lambda, prev.phi);
    // A noisy moment can be beyond the actuators; count what either solver shows solvable.
    solvable += r.ok || s.ok ? 1 : 0;
    if (!r.ok) continue;
    ++ok;
    iterations += r.iterations;
    slow += r.iterations > 20 ? 1 : 0;
    if (!s.ok) continue;
    ++compared;
    const double mine = GroundCost(p, r.lambda, r.phi, r.tau_joint),
                 theirs = GroundCost(p, s.lambda, s.phi, s.tau_joint);
    as_good += mine <= theirs + 1e-4 * (1.0 + theirs) ? 1 : 0;
  }
  EXPECT_GE(solvable, 190);
  EXPECT_GE(ok, solvable - 2) << "of " << solvable << " solvable";
  EXPECT_LE(static_cast<double>(iterations) / ok, 8.0);
  EXPECT_LE(slow, 4) << "trials over 20 iterations";
  EXPECT_GE(as_good, compared * 97 / 100) << as_good << " of " << compared;
}

// Longer chains, where rotors fade to zero thrust more often: the fast solver solves every trial
// SLSQP solves, some only by its second run with the fading rotors held idle (it counts the
// iterations of both runs, so those trials show more than one run's limit).
TEST(GroundAllocationTest, FastSolverSolvesEveryTrialSlsqpSolvesOnFiveAndSixLinks) {
  // Seeds whose 500 trials include such trials (about 1 in 1000 is one: 6 in 10,000 at 5 links).
  for (auto [links, seed] : {std::pair{5, 49u}, std::pair{6, 56u}}) {
    const auto d = model::MakeChainDescription(::delta::testing::DeltaRobot(), links);
    std::mt19937 rng(seed);
    GroundSlsqp reference(links, GroundFormulation::kSubstitutedContactForce);
    GroundSequentialSolver fast;
    int trials = 0, solvable = 0, missed = 0, second_runs = 0, worse = 0;
    while (trials < 500) {
      const auto trial = MakeNoisyStandingTrial(d, rng);
      if (!trial) continue;
      ++trials;
      const auto& [p, prev] = *trial;
      const auto s = reference.Solve(p, prev.lambda, prev.phi);
      const auto r = fast.Solve(p, prev.lambda, prev.phi);
      if (!s.ok) continue;
      ++solvable;
      if (!r.ok) {
        ++missed;
        continue;
      }
      second_runs += r.iterations > GroundSequentialOptions{}.max_iterations ? 1 : 0;
      const double mine = GroundCost(p, r.lambda, r.phi, r.tau_joint),
                   theirs = GroundCost(p, s.lambda, s.phi, s.tau_joint);
      worse += mine > theirs + 1e-4 * (1.0 + theirs) ? 1 : 0;
    }
    EXPECT_EQ(missed, 0) << links << " links, of " << solvable << " solvable";
    EXPECT_GE(second_runs, 1) << links << " links: no trial needed the second run";
    EXPECT_LE(worse, solvable / 50) << links << " links";
  }
}

TEST(GroundAllocationTest, BothSlsqpFormulationsReachTheSameOptimum) {
  std::mt19937 rng(22);
  GroundSlsqp full(3, GroundFormulation::kFullContactForce), sub(3, GroundFormulation::kSubstitutedContactForce);
  int compared = 0, agreed = 0;
  for (int t = 0; t < 200; ++t) {
    Eigen::VectorXd phi_now;
    const auto p = RandomGroundCase(::delta::testing::DeltaRobot(), rng, t % 2 == 0, &phi_now);
    const auto fast = SolveGroundSequential(p, Eigen::VectorXd::Constant(3, 8.0), phi_now);
    if (!fast.ok) continue;
    const SlsqpOptions tight{1e-12, 1e-10, 2000, 0.5};
    const auto a = full.Solve(p, fast.lambda, fast.phi, tight);
    const auto b = sub.Solve(p, fast.lambda, fast.phi, tight);
    if (!a.ok || !b.ok) continue;
    ++compared;
    const double ca = GroundCost(p, a.lambda, a.phi, a.tau_joint), cb = GroundCost(p, b.lambda, b.phi, b.tau_joint);
    // The problem is not convex: from the same start the two local solvers usually, not always,
    // land on the same optimum.
    if (std::abs(ca - cb) <= 1e-5 * (1 + cb) && (a.lambda - b.lambda).norm() < 1e-3) ++agreed;
    // Formulation (i)'s contact force equals the one (ii) implies.
    EXPECT_LT((a.contact_force - SubstitutedContactForce(p, a.lambda, a.phi)).norm(), 1e-6);
  }
  EXPECT_GE(compared, 150);
  EXPECT_GE(agreed, compared * 9 / 10) << agreed << " of " << compared;
}

// A gimbal held at an end of a widened range (MANIPULATION) with a moment that wants it facing the
// other way: the local solvers started there end in a local minimum; the chain solves from the
// gimbal turned over, and what it returns holds against the exact model.
TEST(GroundAllocationTest, AGimbalHeldAtAnEndOfItsRangeIsTriedTurnedOver) {
  const auto& d = ::delta::testing::DeltaRobot();
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> rotor(0, 2);
  int turned = 0, ok = 0;
  for (int t = 0; t < 300; ++t) {
    Eigen::VectorXd phi_now;
    GroundProblem p = RandomGroundCase(d, rng, true, &phi_now);
    p.vertical_lower = Eigen::VectorXd::Constant(3, -1.75);  // control::OutwardRange's widened range
    p.vertical_upper = Eigen::VectorXd::Constant(3, 3 * M_PI / 2 + 0.18);
    phi_now[rotor(rng)] = -1.75 + 1e-3;
    p.phi_current = phi_now;
    GroundAllocator chain(3);
    const auto r = chain.Solve(p, Eigen::VectorXd::Constant(3, 8.0), phi_now);
    if (!r.ok) continue;
    ++ok;
    if (r.reason.find("turned over") != std::string::npos) ++turned;
    const auto c = CheckGroundSolution(p, r.lambda, r.phi);
    EXPECT_LT(c.moment_residual, 1e-6) << r.reason;
    EXPECT_LT(c.max_violation, 1e-6) << r.reason;
  }
  EXPECT_GE(turned, 1) << "no trial needed the turned-over start (" << ok << " of 300 solved)";
  EXPECT_GE(ok, 290) << ok << " of 300, " << turned << " of them turned over";
}

// Standing upright in the standard shape, the rotors vertical (`phi`), with `demanded` about the CoG.
GroundProblem UprightProblem(const Eigen::Vector3d& demanded, Eigen::VectorXd& phi) {
  const auto& d = ::delta::testing::DeltaRobot();
  model::Kinematics k(d);
  phi = Eigen::VectorXd::Constant(3, M_PI / 2);
  ComputeKinematics(d, k, d.standard_joint_angles_rad, phi, M_PI / 2, 0.0);
  return MakeGroundProblem(d, k, model::ComputeContactPoint(d, k), demanded, phi, GroundWeights{}, true);
}

// Standing upright with a yaw moment of 80 N m demanded (beyond the thrusts and the cone): the
// chain meets what part of it the limits allow, within every limit, and says how much.
TEST(GroundAllocationTest, AnImpossibleMomentIsEasedToWhatTheLimitsAllowAndSaysSo) {
  const Eigen::Vector3d demanded(0, 0, 80.0);
  Eigen::VectorXd phi;
  const auto p = UprightProblem(demanded, phi);
  GroundAllocator alloc(3);
  const auto r = alloc.Solve(p, Eigen::VectorXd::Constant(3, 5.0), phi);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.stage, Stage::kEased);
  EXPECT_LT(r.torque_scale, 1.0);
  EXPECT_THAT(r.reason,
              ::testing::HasSubstr("torque eased to " + std::to_string(static_cast<int>(100 * r.torque_scale)) +
                                   " %: no start meets the demanded torque"));
  GroundProblem eased = p;
  SetDemandedTorque(eased, r.torque_scale * demanded);
  const auto met = CheckGroundSolution(eased, r.lambda, r.phi);
  EXPECT_LT(met.moment_residual, 1e-6) << "the eased moment is met";
  EXPECT_LT(met.max_violation, 1e-6);
  EXPECT_GT(CheckGroundSolution(p, r.lambda, r.phi).moment_residual, 1.0) << "not the demanded one";
}

// A pose no command holds (no thrust, and joints without torque against gravity): the chain
// fails, says why, and never hands out NaN.
TEST(GroundAllocationTest, APoseNoCommandHoldsIsReportedAsAFailureWithReason) {
  Eigen::VectorXd phi;
  auto p = UprightProblem(Eigen::Vector3d(0, 0, 80.0), phi);
  p.tau_max = 0.0;
  p.g.max_thrust_N.setZero();
  GroundAllocator alloc(3);
  const auto r = alloc.Solve(p, Eigen::VectorXd::Constant(3, 5.0), phi);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stage, Stage::kLastGood);
  EXPECT_TRUE(r.lambda.allFinite() && r.phi.allFinite());
  EXPECT_THAT(r.reason, ::testing::HasSubstr("no good command yet"));
}

}  // namespace
}  // namespace delta::allocation
