#include "delta/allocation/flight_allocation.hpp"

#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_fixture.hpp"
#include "test_domain.hpp"

namespace delta::allocation {
namespace {

using ::testing::HasSubstr;

// The three-link robot in its standard (flight) joint angles, at rest.
struct StandardShape {
  StandardShape() : k(::delta::testing::DeltaRobot()) {
    ComputeKinematics(::delta::testing::DeltaRobot(), k, ::delta::testing::DeltaRobot().standard_joint_angles_rad,
                      Eigen::VectorXd::Zero(3));
    g = model::MakeRotorGeometry(::delta::testing::DeltaRobot(), k);
  }
  model::Kinematics k;
  model::RotorGeometry g;
};

struct Case {
  model::RotorGeometry g;
  Wrench w;
};

// Feasible by construction: the wrench of random thrusts within bounds and random angles.
Case RandomFeasible(const model::RobotDescription& d, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  model::Kinematics k(d);
  Eigen::VectorXd q = d.standard_joint_angles_rad;
  for (int j = 0; j < q.size(); ++j) q[j] = 0.3 + 1.79 * U(rng);
  ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(d.link_count()));
  Case c{model::MakeRotorGeometry(d, k), Wrench::Zero()};
  Eigen::VectorXd lambda(d.link_count()), phi(d.link_count());
  for (int i = 0; i < d.link_count(); ++i) {
    lambda[i] = 4.0 + 14.0 * U(rng);
    phi[i] = -0.8 + 1.6 * U(rng);
  }
  c.w = model::WrenchAtCog(c.g, lambda, phi);
  return c;
}

TEST(FlightAllocationTest, FastSolverMeetsRandomFeasibleWrenchesExactly) {
  std::mt19937 rng(7);
  int ok = 0;
  for (int t = 0; t < 500; ++t) {
    const Case c = RandomFeasible(::delta::testing::DeltaRobot(), rng);
    const auto r = SolveFlightSequential(c.g, c.w, nullptr, nullptr);
    if (!r.ok) continue;
    ++ok;
    EXPECT_LT((model::WrenchAtCog(c.g, r.lambda, r.phi) - c.w).norm(), 1e-6);
    EXPECT_GE(r.lambda.minCoeff(), 0.0);
    EXPECT_LE(r.lambda.maxCoeff(), 26.5);
  }
  EXPECT_GE(ok, 490) << "cold starts from the zero-tilt solution converge almost always";
}

TEST(FlightAllocationTest, SlsqpMeetsRandomFeasibleWrenchesAndBounds) {
  std::mt19937 rng(8);
  FlightSlsqp slsqp(3);
  // What the solver reaches, not how fast (the bench measures that): the run-time cap of the
  // controller's options would count a loaded machine's slow solve as a failure.
  SlsqpOptions untimed;
  untimed.max_time_s = 1.0;
  int ok = 0;
  for (int t = 0; t < 300; ++t) {
    const Case c = RandomFeasible(::delta::testing::DeltaRobot(), rng);
    const auto lin = SolveFlightLinear(c.g, c.w);
    const auto r = slsqp.Solve(c.g, c.w, lin.lambda, lin.phi, untimed);
    if (!r.ok) continue;
    ++ok;
    EXPECT_LT((model::WrenchAtCog(c.g, r.lambda, r.phi) - c.w).norm(), 1e-6);
    EXPECT_GE(r.lambda.minCoeff(), 0.0);
    EXPECT_LE(r.lambda.maxCoeff(), 26.5 + 1e-9);
  }
  EXPECT_GE(ok, 290);
}

TEST(FlightAllocationTest, SolversAgreeAroundHover) {
  const auto& d = ::delta::testing::DeltaRobot();
  const StandardShape shape;
  const auto& k = shape.k;
  const model::RotorGeometry& g = shape.g;
  std::mt19937 rng(9);
  std::normal_distribution<double> N(0, 1);
  FlightSlsqp slsqp(3);
  Wrench hover;
  hover << 0, 0, k.mass_kg * d.gravity_mps2, 0, 0, 0;
  for (int t = 0; t < 200; ++t) {
    Wrench w = hover;
    for (int i = 0; i < 3; ++i) w[i] += 2.0 * N(rng);
    for (int i = 3; i < 6; ++i) w[i] += 0.4 * N(rng);
    const auto fast = SolveFlightSequential(g, w, nullptr, nullptr);
    ASSERT_TRUE(fast.ok) << fast.reason;
    const auto lin = SolveFlightLinear(g, w);
    const auto ref = slsqp.Solve(g, w, lin.lambda, lin.phi, SlsqpOptions{1e-12, 1e-10, 1000, 0.05});
    ASSERT_TRUE(ref.ok) << ref.reason;
    EXPECT_LT((fast.lambda - ref.lambda).norm(), 1e-5) << t;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(Unwrap(fast.phi[i], ref.phi[i]), ref.phi[i], 1e-5);
  }
}

TEST(FlightAllocationTest, InfeasibleTargetIsReportedNotClamped) {
  const StandardShape shape;
  const model::RotorGeometry& g = shape.g;
  FlightAllocator alloc(3);
  Wrench w;
  w << 0, 0, 120.0, 0, 0, 0;  // more than 3 x 26.5 N
  const auto r = alloc.Solve(g, w);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.infeasible);
  EXPECT_NE(r.stage, Stage::kFast);
  EXPECT_TRUE(r.lambda.allFinite() && r.phi.allFinite());
  EXPECT_THAT(r.reason, HasSubstr("thrust bound"));
  EXPECT_GT(r.residual, 1.0);
}

TEST(FlightAllocationTest, ChainWarmStartsAndHoldsLastGoodOnFailure) {
  const auto& d = ::delta::testing::DeltaRobot();
  const StandardShape shape;
  const auto& k = shape.k;
  const model::RotorGeometry& g = shape.g;
  FlightAllocator alloc(3);
  Wrench hover;
  hover << 0, 0, k.mass_kg * d.gravity_mps2, 0, 0, 0;
  const auto first = alloc.Solve(g, hover);
  ASSERT_TRUE(first.ok);
  EXPECT_EQ(first.stage, Stage::kFast);
  const auto again = alloc.Solve(g, hover);
  EXPECT_LE(again.iterations, 2) << "warm start from the previous solution";
  Wrench bad = hover;
  bad[2] = 500.0;
  const auto held = alloc.Solve(g, bad);
  EXPECT_EQ(held.stage, Stage::kLastGood);
  EXPECT_LT((held.lambda - first.lambda).norm(), 1e-9);
  EXPECT_THAT(held.reason, HasSubstr("holding the last good command"));
}

TEST(FlightAllocationTest, SevenLinkChainIsAllocatedWithMinimumThrust) {
  const auto d = model::MakeChainDescription(::delta::testing::DeltaRobot(), 7);
  model::Kinematics k(d);
  ComputeKinematics(d, k, d.standard_joint_angles_rad, Eigen::VectorXd::Zero(7));
  const model::RotorGeometry g = model::MakeRotorGeometry(d, k);
  Wrench w;
  w << 1.0, -0.5, k.mass_kg * d.gravity_mps2, 0.2, -0.1, 0.3;
  const auto fast = SolveFlightSequential(g, w, nullptr, nullptr);
  ASSERT_TRUE(fast.ok) << fast.reason;
  FlightSlsqp slsqp(7);
  const auto ref = slsqp.Solve(g, w, fast.lambda, fast.phi, SlsqpOptions{1e-12, 1e-10, 2000, 0.1});
  ASSERT_TRUE(ref.ok) << ref.reason;
  EXPECT_NEAR(fast.lambda.squaredNorm(), ref.lambda.squaredNorm(), 1e-6 * ref.lambda.squaredNorm());
}

}  // namespace
}  // namespace delta::allocation
