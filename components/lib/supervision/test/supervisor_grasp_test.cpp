// The supervisor core's grasp (CMD_GRASP / CMD_RELEASE) and magnet (CMD_MAGNET) requests, tick by tick.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/model/grasp_geometry.hpp"
#include "supervisor_rig.hpp"

namespace delta::supervision {
namespace {

TEST(SupervisorGraspTest, ClosesHoldsRefusesOtherJointCommandsAndReleasesOnTheGround) {
  ArmedRig rig;
  const auto& d = testing::DeltaRobot();
  // Opened wider than the box first (the standard shape closes the end links on each other).
  const std::vector<double> open{1.5, 1.5};
  ASSERT_TRUE(rig.Tick({JointsRequest(1.5)}).mode.last_request_accepted);
  rig.SendJointServos(open, 0.1);
  SupervisorOutput out = rig.Tick({GraspRequest({delta_msg_GRASP_BY_WIDTH, 0.20, 0.2})});
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.grasp_state, delta_msg_GRASP_CLOSING);
  const std::vector<double> closing = BoardJoints(rig.board, out);
  ASSERT_EQ(closing.size(), 2u);
  EXPECT_NEAR(model::EndLinkGap(d, Eigen::Map<const Eigen::VectorXd>(closing.data(), 2)), 0.18, 1e-6)
      << "2 cm narrower than the box";
  for (int k = 0; k < 40; ++k) {
    rig.SendJointServos({closing[0] - 0.1, closing[1] - 0.1}, 0.45);
    out = rig.Tick();
  }
  EXPECT_EQ(out.mode.grasp_state, delta_msg_GRASP_HELD) << out.mode.grasp_status;
  EXPECT_DOUBLE_EQ(out.mode.grasp_mass_kg, 0.2);
  rig.SendJointServos({closing[0] - 0.1, closing[1] - 0.1}, 0.4);
  out = rig.Tick({JointsRequest(1.5)});
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("the grasp sets the joints"));
  rig.SendJointServos({closing[0] - 0.1, closing[1] - 0.1}, 0.4);
  out = rig.Request(delta_msg_CMD_RELEASE);
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.grasp_state, delta_msg_GRASP_OPEN);
  EXPECT_EQ(BoardJoints(rig.board, out), open) << "back to the joints before the grasp";
  EXPECT_DOUBLE_EQ(out.mode.grasp_mass_kg, 0.0);
}

TEST(SupervisorGraspTest, BadGraspsAndReleasesAreRefusedWithTheReason) {
  ArmedRig rig;
  auto refused = [&](std::vector<double> args, const std::string& why) {
    const SupervisorOutput out = rig.Tick({GraspRequest(std::move(args))});
    EXPECT_FALSE(out.mode.last_request_accepted) << why;
    EXPECT_THAT(out.mode.last_request_error, HasSubstr(why));
    EXPECT_EQ(out.mode.grasp_state, delta_msg_GRASP_OPEN);
  };
  refused({delta_msg_GRASP_BY_WIDTH, 3.0}, "an object 3.000 m wide cannot be held");
  refused({delta_msg_GRASP_BY_WIDTH, 0.2, -1.0}, "mass must be a finite number >= 0 kg");
  refused({delta_msg_GRASP_BY_JOINTS, 1.0}, "WIDTH [MASS] or joints Q1..2 [MASS] expected");
  refused({7.0, 0.2}, "WIDTH [MASS] or joints");
  refused({delta_msg_GRASP_BY_JOINTS, 9.0, 1.0}, "grasp: q1 = 9 rad outside the joint limits");
  refused({delta_msg_GRASP_BY_WIDTH, 0.2, 3.0}, "grasp: 3.000 kg is beyond the payload limit of");
  SupervisorOutput out = rig.Request(delta_msg_CMD_RELEASE);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("release: nothing is grasped"));
  StandingRig standing(2);
  out = standing.Tick({GraspRequest({delta_msg_GRASP_BY_WIDTH, 0.2})});
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("grasp: only while hovering, or on the ground before standing"));
}

// Holding the object, the robot takes off: a release in the air would drop it and is refused;
// the servos going silent fails the grasp (it cannot be watched) and the links open.
TEST(SupervisorGraspTest, NoReleaseInTheAirAndAGraspThatCannotBeWatchedFails) {
  ArmedRig rig;
  ASSERT_TRUE(rig.Tick({JointsRequest(1.6)}).mode.last_request_accepted);
  rig.SendJointServos({1.6, 1.6}, 0.0);
  SupervisorOutput out = rig.Tick({GraspRequest({delta_msg_GRASP_BY_JOINTS, 2.0, 2.0, 0.2})});
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  for (int k = 0; k < 40; ++k) {
    rig.SendJointServos({1.9, 1.9}, 0.5);
    out = rig.Tick();
  }
  ASSERT_EQ(out.mode.grasp_state, delta_msg_GRASP_HELD);
  rig.SendJointServos({1.9, 1.9}, 0.5);
  out = rig.Request(delta_msg_CMD_TAKEOFF);
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  rig.SendJointServos({1.9, 1.9}, 0.5);
  out = rig.Request(delta_msg_CMD_RELEASE);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("release: holding an object in flight"));
  EXPECT_EQ(out.mode.grasp_state, delta_msg_GRASP_HELD);
  rig.TickUntil([](const SupervisorOutput& o) { return o.mode.grasp_state == delta_msg_GRASP_FAILED; }, 40);
  out = rig.Tick();
  EXPECT_EQ(out.mode.grasp_state, delta_msg_GRASP_FAILED);
  EXPECT_THAT(out.mode.grasp_status, HasSubstr("no joint servo states"));
}

// The magnet's driver is told the state at the start and on every change, never in between; on
// is accepted anywhere, off in flight only as a hand-over, and malformed requests say what is
// expected.
TEST(SupervisorMagnetTest, SwitchesOnAnywhereOffInFlightOnlyAsAHandOverAndTellsTheDriverOnChanges) {
  ArmedRig rig;
  SupervisorOutput out = rig.Tick({RequestWith(delta_msg_CMD_MAGNET, {1.0, 0.1}, 7)});
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  ASSERT_TRUE(out.magnet.has_value());
  EXPECT_TRUE(out.magnet->on);
  EXPECT_EQ(out.magnet->request_id, 7u);
  EXPECT_TRUE(out.mode.magnet_on);
  EXPECT_DOUBLE_EQ(out.mode.magnet_mass_kg, 0.1) << "the flight model carries the tool";
  EXPECT_THAT(out.mode.magnet_status, HasSubstr("on since"));
  EXPECT_FALSE(rig.Tick().magnet.has_value()) << "unchanged: nothing to tell";
  EXPECT_FALSE(rig.Tick({RequestWith(delta_msg_CMD_MAGNET, {1.0, 0.1}, 8)}).magnet.has_value()) << "already on";
  for (const auto& bad : std::vector<std::vector<double>>{{}, {0.5}, {0.0, 2.0}, {0.0, 1.0, 1.0}}) {
    out = rig.Tick({RequestWith(delta_msg_CMD_MAGNET, bad)});
    EXPECT_FALSE(out.mode.last_request_accepted) << bad.size() << " values";
    EXPECT_THAT(out.mode.last_request_error, HasSubstr("magnet: on [MASS], off or off handover expected"));
    EXPECT_TRUE(out.mode.magnet_on);
  }
  out = rig.Tick({RequestWith(delta_msg_CMD_MAGNET, {1.0, -0.1})});
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("the tool's mass must be a finite number >= 0 kg"));
  EXPECT_DOUBLE_EQ(out.mode.magnet_mass_kg, 0.1) << "unchanged by a refusal";
  ASSERT_TRUE(rig.Request(delta_msg_CMD_TAKEOFF).mode.last_request_accepted);
  out = rig.Tick({RequestWith(delta_msg_CMD_MAGNET, {0.0})});
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("would drop the tool"));
  EXPECT_TRUE(out.mode.magnet_on);
  EXPECT_FALSE(out.magnet.has_value());
  out = rig.Tick({RequestWith(delta_msg_CMD_MAGNET, {0.0, delta_msg_MAGNET_HANDOVER}, 9)});
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  ASSERT_TRUE(out.magnet.has_value());
  EXPECT_FALSE(out.magnet->on);
  EXPECT_THAT(out.mode.magnet_status, HasSubstr("hand-over"));
  EXPECT_DOUBLE_EQ(out.mode.magnet_mass_kg, 0.0) << "the tool left the model with the magnet";
}

TEST(SupervisorMagnetTest, TheFirstTickTellsTheDriverTheMagnetIsOffAndOffIsAcceptedOnTheGround) {
  ArmedRig rig;
  // ArmedRig has ticked already: the start's command went out then; a fresh supervisor sends it.
  SupervisorRig fresh;
  const SupervisorOutput first = fresh.Tick();
  ASSERT_TRUE(first.magnet.has_value());
  EXPECT_FALSE(first.magnet->on);
  EXPECT_EQ(first.magnet->request_id, 0u);
  ASSERT_TRUE(rig.Tick({RequestWith(delta_msg_CMD_MAGNET, {1.0})}).mode.last_request_accepted);
  const SupervisorOutput off = rig.Tick({RequestWith(delta_msg_CMD_MAGNET, {0.0})});
  ASSERT_TRUE(off.mode.last_request_accepted) << off.mode.last_request_error;
  ASSERT_TRUE(off.magnet.has_value());
  EXPECT_FALSE(off.magnet->on);
}

}  // namespace
}  // namespace delta::supervision
