// The paper's grasping flight in the twin (config/scenes/grasp_flight.yaml: the 200 g box held by
// a hand): the robot takes off, opens its end links, comes down on the box, grasps it by its
// width with its mass through the supervisor, the hand lets go, and it carries the box through
// an xy and a yaw step and lands holding it.
#include <gtest/gtest.h>

#include "../component/host_fixture.hpp"
#include "metrics_file.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

TEST(GraspFlightScenario, TheBoxIsCarriedWithinThePapersErrorsAndLandedInTheGrasp) {
  const std::string out = TempPath("grasp_flight");
  auto [rc, log] = RunCli({"scenario", "run", "grasp-flight", "--container", "--seed", "2", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_LT(m.Number("max_pos_err_m"), 0.15) << m.text();
  EXPECT_LT(m.Number("max_att_err_rad"), 0.15) << m.text();
  EXPECT_LE(m.Number("box_slip_m"), 0.02) << "the box on link 1 from the let-go\n" << m.text();
  EXPECT_LE(m.Number("box_turn_rad"), 0.1) << m.text();
  EXPECT_GE(m.Number("thrust_margin_frac"), 0.10) << m.text();
  EXPECT_TRUE(m.Flag("release_thrust_signs_as_paper")) << "links 1 and 3 rise, link 2 falls\n" << m.text();
  EXPECT_NEAR(m.Number("thrust_estimated_mass_kg"), m.Number("box_mass_kg"), 0.03) << "from the thrust at hover\n"
                                                                                   << m.text();
  EXPECT_TRUE(m.Flag("landed")) << m.text();
  EXPECT_TRUE(m.Flag("landed_holding")) << m.text();
  EXPECT_GT(m.Number("landed_squeeze_N"), 0.1) << "the links still squeeze it on the floor\n" << m.text();
  EXPECT_LE(m.Number("landed_box_slip_m"), 0.06) << "slid up 4.5 cm as it met the floor, no more\n" << m.text();
}

// The box from 0.2 to 1.6 kg: the paper's box and twice it are carried; every heavier one is
// refused with the reason (the grip check, then the payload pre-check) and the robot lands
// without it: the limit is found without a crash.
TEST(GraspMassSweep, HeavierBoxesAreRefusedWithTheReasonAndEveryRunEndsLanded) {
  const std::string out = TempPath("grasp_mass_sweep");
  auto [rc, log] = RunCli({"scenario", "run", "grasp-mass-sweep", "--container", "--seed", "3", "--out", out}, 190s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("every_run_landed")) << m.text();
  EXPECT_GE(m.Number("carried_up_to_kg"), 0.4 - 1e-9) << m.text();
  EXPECT_LE(m.Number("carried_up_to_kg"), m.Number("analysed_limit_kg")) << m.text();
  EXPECT_NEAR(m.Number("analysed_limit_kg"), 1.093, 0.01) << "delta analyze payload at the box's width, mu 1\n"
                                                          << m.text();
  const std::string failure = m.Text("first_failure_reason");
  EXPECT_NE(failure.find("carries"), std::string::npos) << "the grip check says what the squeeze carries\n" << failure;
}

}  // namespace
}  // namespace delta::testing
