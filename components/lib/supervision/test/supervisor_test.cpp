// The supervisor's core on a manual clock (10 ms ticks, as the component runs it) against a
// board-link double: what reaches the board, and when, to the tick.
#include "delta/supervision/supervisor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/model/grasp_geometry.hpp"
#include "robot_fixture.hpp"

namespace delta::supervision {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kTickNs = 10'000'000;
constexpr int64_t kMs = 1'000'000;

// One input as its port holds it: the last sample, when it came, how old it may be.
template <class T>
struct Stream {
  std::optional<T> value;
  int64_t received_ns = 0, max_age_ns = 0;  // 0: no maximum age
  bool updated = false;
  void Send(const T& v, int64_t now_ns) {
    value = v;
    received_ns = now_ns;
    updated = true;
  }
  Latest<T> At(int64_t now_ns) {
    Latest<T> l{value, value && (max_age_ns == 0 || now_ns - received_ns <= max_age_ns), updated};
    updated = false;
    return l;
  }
};

// The bridge and the board behind it, reduced to the arm state the bridge reports: every
// command is acknowledged at once; a stream that stops for 200 ms while armed makes the bridge
// send FORCE_LANDING (the board descends, still armed).
struct BoardDouble {
  bool armed = false, known = true, landing = false;
  int64_t last_command_ns = -1;
  int commands = 0;
  void Take(const std::optional<msg::ActuatorCommand>& c, int64_t now_ns) {
    if (c) {
      ++commands;
      last_command_ns = now_ns;
      if (c->armed != armed || !known) landing = false;
      armed = c->armed || (armed && landing);
      known = true;
    } else if (armed && last_command_ns >= 0 && now_ns - last_command_ns > 200 * kMs) {
      landing = true;
    }
  }
  msg::BoardStatus Status() const {
    msg::BoardStatus s{};
    s.link_up = true;
    s.armed = armed;
    s.arm_state_known = known;
    s.force_landing = landing;
    return s;
  }
};

// The robot lying still on the floor in its standard shape, with every producer alive; a test
// switches producers off or changes the robot's pose.
class SupervisorRig {
 public:
  SupervisorRig() : sup_(SupervisorConfig{}, testing::DeltaRobot()) {
    state_.max_age_ns = 500 * kMs;
    imu_.max_age_ns = 100 * kMs;
    flight_.max_age_ns = ground_.max_age_ns = 100 * kMs;
    battery_.max_age_ns = 1000 * kMs;
    board_status_.max_age_ns = 300 * kMs;
    const auto& d = testing::DeltaRobot();
    robot_.valid = true;
    robot_.health = delta_msg_EST_OK;
    robot_.q_WB[0] = robot_.q_WC[0] = 1.0;
    robot_.joint_count = static_cast<uint8_t>(d.joint_count());
    for (int j = 0; j < d.joint_count(); ++j) robot_.joint_angle_rad[j] = d.standard_joint_angles_rad[j];
    robot_.gimbal_count = static_cast<uint8_t>(d.link_count());
  }

  SupervisorOutput Tick(std::vector<msg::ModeCommand> requests = {}) {
    if (estimator_on) state_.Send(robot_, now_ns);
    imu_.Send(ImuAtRest(), now_ns);
    if (allocators_on) {
      flight_.Send(AllocatorCommand(delta_msg_ALLOC_FLIGHT), now_ns);
      ground_.Send(AllocatorCommand(delta_msg_ALLOC_GROUND), now_ns);
    }
    msg::BatteryState b{};
    b.voltage_V = 24.0;
    b.voltage_valid = true;
    battery_.Send(b, now_ns);
    if (bridge_on && now_ns % (100 * kMs) == 0) board_status_.Send(board.Status(), now_ns);
    SupervisorFrame f;
    f.now = core::Time{now_ns};
    f.state = state_.At(now_ns);
    f.imu = imu_.At(now_ns);
    f.flight = flight_.At(now_ns);
    f.ground = ground_.At(now_ns);
    f.trajectory = trajectory_.At(now_ns);
    f.battery = battery_.At(now_ns);
    f.teleop = teleop_.At(now_ns);
    f.manipulation = manipulation_.At(now_ns);
    f.board_status = board_status_.At(now_ns);
    servos_.max_age_ns = 200 * kMs;
    f.servos = servos_.At(now_ns);
    f.requests = std::move(requests);
    SupervisorOutput out = sup_.Step(f);
    board.Take(out.board, now_ns);
    now_ns += kTickNs;
    return out;
  }
  SupervisorOutput Request(delta_msg_ModeCommandKind kind) {
    msg::ModeCommand r{};
    r.kind = kind;
    r.request_id = ++request_id_;
    return Tick({r});
  }
  // Ticks until `done` holds for an output (at most `limit` ticks); the number of ticks taken.
  int TickUntil(const std::function<bool(const SupervisorOutput&)>& done, int limit = 1000) {
    for (int k = 1; k <= limit; ++k) {
      if (done(Tick())) return k;
    }
    return -1;
  }
  // Link plane vertical, as when standing or rolling on the frames.
  void StandOnFrames() {
    robot_.q_WB[0] = robot_.q_WC[0] = std::sqrt(0.5);
    robot_.q_WB[1] = robot_.q_WC[1] = std::sqrt(0.5);
  }
  Supervisor& sup() { return sup_; }
  msg::RobotState& robot() { return robot_; }
  void SendManipulation(const msg::ManipulationSetpoint& m) { manipulation_.Send(m, now_ns); }
  // The joint servos at `q`, each loaded to `load` of its stall torque.
  void SendJointServos(const std::vector<double>& q, double load) {
    msg::ServoStates s{};
    for (size_t j = 0; j < q.size(); ++j) {
      auto& sv = s.servos[s.count++];
      sv.index = static_cast<uint8_t>(2 * j + 1);
      sv.kind = delta_msg_SERVO_JOINT;
      sv.link = static_cast<uint8_t>(j);
      sv.angle_rad = q[j];
      sv.load_frac = load;
    }
    servos_.Send(s, now_ns);
  }
  void SendTeleop(bool deadman, double forward, double yaw) {
    msg::TeleopCommand c{};
    c.deadman = deadman;
    c.linear[0] = forward;
    c.angular[2] = yaw;
    teleop_.Send(c, now_ns);
  }

  BoardDouble board;
  int64_t now_ns = 0;
  bool estimator_on = true, allocators_on = true, bridge_on = true;

 private:
  static msg::ImuSample ImuAtRest() {
    msg::ImuSample m{};
    m.acc_mps2[2] = 9.80665;
    m.acc_valid = m.gyro_valid = true;
    return m;
  }
  msg::ActuatorCommand AllocatorCommand(delta_msg_AllocatorId who) const {
    msg::ActuatorCommand c{};
    c.allocator = who;
    c.stage = delta_msg_STAGE_FAST;
    c.solver_ok = true;
    c.rotor_count = 3;
    for (int i = 0; i < 3; ++i) c.thrust_N[i] = 10.0;
    c.header.sample_stamp_ns = now_ns;
    return c;
  }

  Supervisor sup_;
  msg::RobotState robot_{};
  Stream<msg::RobotState> state_;
  Stream<msg::ImuSample> imu_;
  Stream<msg::ActuatorCommand> flight_, ground_;
  Stream<msg::PoseSetpoint> trajectory_;
  Stream<msg::BatteryState> battery_;
  Stream<msg::TeleopCommand> teleop_;
  Stream<msg::ManipulationSetpoint> manipulation_;
  Stream<msg::BoardStatus> board_status_;
  Stream<msg::ServoStates> servos_;
  uint32_t request_id_ = 0;
};

TEST(SupervisorTest, WithoutBoardStatusTheFirstCommandIsDisarmedAfterExactlyOneSecond) {
  SupervisorRig rig;
  rig.bridge_on = false;
  EXPECT_EQ(rig.TickUntil([](const SupervisorOutput& o) { return o.board.has_value(); }), 101)
      << "ticks at 0 .. 990 ms hold the board command; the tick at 1000 ms sends it";
  EXPECT_EQ(rig.board.commands, 1);
  EXPECT_FALSE(rig.board.armed);
}

TEST(SupervisorTest, WithBoardStatusTheFirstTickCommands) {
  SupervisorRig rig;
  const SupervisorOutput out = rig.Tick();
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
  EXPECT_EQ(out.board->allocator, delta_msg_ALLOC_SUPERVISOR_SAFE);
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_ARM_OFF);
}

TEST(SupervisorTest, ArmIsRefusedUntilTheBoardHasAcknowledgedDisarmedThenArmsAfterTheBoardInfoDelay) {
  SupervisorRig rig;
  rig.board.known = false;  // a bridge that has just (re)started
  SupervisorOutput out = rig.Request(delta_msg_CMD_ARM);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("board"));
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("board not confirmed disarmed (BOARD_UNKNOWN)"));
  // The disarmed command of that tick is acknowledged; the next status (at 100 ms) says so.
  while (rig.now_ns <= 100 * kMs) rig.Tick();
  out = rig.Request(delta_msg_CMD_ARM);
  EXPECT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_START);
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed) << "START: the board gets its info before the motors arm";
  const int ticks = rig.TickUntil([](const SupervisorOutput& o) { return o.board && o.board->armed; });
  EXPECT_EQ(ticks, 30) << "arm_delay_s = 0.3 s at 10 ms";
  EXPECT_TRUE(rig.board.armed);
}

TEST(SupervisorTest, ABoardFoundArmedInTheAirIsForceLandedAndDisarmedAfterHalfASecondAtRest) {
  SupervisorRig rig;
  rig.board.armed = true;  // a predecessor died in flight
  SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_FORCE_LANDING);
  EXPECT_FALSE(out.board.has_value()) << "force landing: the stream stops, the bridge and the board land";
  ASSERT_FALSE(out.log.empty());
  EXPECT_THAT(out.log.front().text, HasSubstr("board found armed at supervisor start-up"));
  // The IMU reads rest throughout: the rest check decides alone (land_check_duration_s).
  const int ticks =
      rig.TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_OFF; });
  EXPECT_EQ(ticks, 50) << "at rest from the adoption at 0 ms: ARM_OFF in the tick at 500 ms";
  out = rig.Tick();
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
  EXPECT_FALSE(rig.board.armed);
}

TEST(SupervisorTest, ABoardFoundArmedOnTheFramesStopsTheMotorsAtOnce) {
  SupervisorRig rig;
  rig.board.armed = true;
  rig.StandOnFrames();
  const SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_ARM_OFF);
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("on its frames: motors stopped"));
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
  EXPECT_FALSE(rig.board.armed);
}

// Armed on the floor (ARM_ON), then the state machine's failsafes.
class ArmedRig : public SupervisorRig {
 public:
  ArmedRig() {
    Request(delta_msg_CMD_ARM);
    TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_ON; });
  }
};

TEST(SupervisorTest, AStaleRobotStateOnTheGroundStopsTheMotorsOnTheFirstTickPastItsMaximumAge) {
  ArmedRig rig;
  ASSERT_EQ(rig.sup().flight_state(), delta_msg_FS_ARM_ON);
  rig.StandOnFrames();
  SupervisorOutput out = rig.Request(delta_msg_CMD_STAND);
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_STANDING);
  rig.estimator_on = false;  // the last state was the one of the STAND tick
  const int ticks =
      rig.TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_OFF; });
  EXPECT_EQ(ticks, 51) << "max age 500 ms: 510 ms after the last state is the first tick with it stale";
  out = rig.Tick();
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("estimator unhealthy (robot state stale)"));
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
}

TEST(SupervisorTest, AStaleGroundAllocatorWhileStandingStopsTheMotorsWithTheReason) {
  ArmedRig rig;
  rig.StandOnFrames();
  rig.Request(delta_msg_CMD_STAND);
  rig.allocators_on = false;
  const int ticks =
      rig.TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_OFF; });
  EXPECT_EQ(ticks, 11) << "max age 100 ms: 110 ms after the STAND tick's command is the first tick with it stale";
  const SupervisorOutput out = rig.Tick();
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("ground allocator command stale, motors stopped"));
  EXPECT_FALSE(rig.board.armed);
}

TEST(SupervisorTest, TheSameFramesGiveTheSameDecisions) {
  auto run = [] {
    ArmedRig rig;
    rig.StandOnFrames();
    rig.Request(delta_msg_CMD_STAND);
    std::vector<double> thrusts;
    for (int k = 0; k < 200; ++k) {
      const auto out = rig.Tick();
      thrusts.push_back(out.board ? out.board->thrust_N[0] : -1.0);
    }
    return thrusts;
  };
  EXPECT_EQ(run(), run());
}

TEST(SupervisorTest, AStalledTickIsInTheLog) {
  SupervisorRig rig;
  rig.Tick();
  rig.now_ns += 300 * kMs;  // the supervisor did not run for 0.31 s
  const SupervisorOutput out = rig.Tick();
  bool said = false;
  for (const auto& l : out.log)
    said = said || l.text.rfind("flight state machine: 0.310 s since the previous update", 0) == 0;
  EXPECT_TRUE(said);
}

// Standing on the frames after the stand-up, the contact on `link` (0-based).
class StandingRig : public ArmedRig {
 public:
  explicit StandingRig(int link) {
    StandOnFrames();
    robot().contact_valid = true;
    robot().contact_link = static_cast<uint8_t>(link);
    Request(delta_msg_CMD_STAND);
    TickUntil([](const SupervisorOutput&) { return false; }, 510);  // the 5 s stand-up and some
  }
  msg::ManipulationSetpoint Ground(double pitch, double q1, double q2) const {
    msg::ManipulationSetpoint m{};
    m.domain = delta_msg_MD_GROUND;
    m.joint_count = 2;
    m.joint_target_rad[0] = q1;
    m.joint_target_rad[1] = q2;
    m.baselink_pitch_rad = pitch;
    return m;
  }
};

TEST(SupervisorManipulationTest, TheMotionFlagNeedsAnEndLinkOnTheGroundOrHovering) {
  ArmedRig lying;
  SupervisorOutput out = lying.Request(delta_msg_CMD_MANIPULATION);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("manipulation: stand on the ground or hover first"));
  StandingRig on_baselink(1);
  out = on_baselink.Request(delta_msg_CMD_MANIPULATION);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("stand on link 1 or link 3 (the contact is on link 2)"));
  StandingRig on_link1(0);
  out = on_link1.Request(delta_msg_CMD_MANIPULATION);
  EXPECT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.motion_mode, delta_msg_MM_MANIPULATION);
}

TEST(SupervisorManipulationTest, SetpointsAreFollowedOnlyInManipulationAndRefusalsSayWhy) {
  StandingRig rig(0);
  rig.SendManipulation(rig.Ground(0.0, 1.5, 1.8));
  SupervisorOutput out = rig.Tick();
  EXPECT_STREQ(out.mode.manipulation_status, "manipulation setpoint refused: not in MANIPULATION");
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->joint_targets_valid) << "the joints stay where they are";
  rig.Request(delta_msg_CMD_MANIPULATION);
  rig.SendManipulation(rig.Ground(0.005, 1.5, 1.8));
  out = rig.Tick();
  EXPECT_STREQ(out.mode.manipulation_status, "following the whole-body IK");
  ASSERT_TRUE(out.board && out.board->joint_targets_valid);
  EXPECT_DOUBLE_EQ(out.board->joint_target_rad[0], 1.5);
  EXPECT_DOUBLE_EQ(out.board->joint_target_rad[1], 1.8);
  ASSERT_TRUE(out.setpoint && out.setpoint->baselink_rpy_valid);
  EXPECT_DOUBLE_EQ(out.setpoint->rpy_WB_rad[1], 0.005);
  EXPECT_DOUBLE_EQ(out.setpoint->rpy_WB_rad[0], M_PI / 2);
  // A jump of the baselink beyond the rolling rate limit (1 rad/s) is refused, not smoothed.
  rig.SendManipulation(rig.Ground(0.5, 1.5, 1.8));
  out = rig.Tick();
  EXPECT_THAT(out.mode.manipulation_status, HasSubstr("exceeds the rolling rate limits"));
  EXPECT_DOUBLE_EQ(out.setpoint->rpy_WB_rad[1], 0.005) << "the last reference holds";
  // Joints outside the description's limits.
  rig.SendManipulation(rig.Ground(0.005, 1.5, 2.5));
  out = rig.Tick();
  EXPECT_THAT(out.mode.manipulation_status, HasSubstr("q2 = 2.5 rad outside the joint limits"));
  EXPECT_DOUBLE_EQ(out.board->joint_target_rad[1], 1.8);
  // Back to locomotion: the IK no longer moves the robot, and roll is allowed again.
  out = rig.Request(delta_msg_CMD_LOCOMOTION);
  EXPECT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  rig.SendManipulation(rig.Ground(0.006, 1.5, 1.8));
  out = rig.Tick();
  EXPECT_STREQ(out.mode.manipulation_status, "manipulation setpoint refused: not in MANIPULATION");
}

TEST(SupervisorManipulationTest, JointCommandsAndRollAreRefusedWhileTheIkHasTheJoints) {
  StandingRig rig(2);
  ASSERT_TRUE(rig.Request(delta_msg_CMD_MANIPULATION).mode.last_request_accepted);
  msg::ModeCommand joints{};
  joints.kind = delta_msg_CMD_JOINTS;
  joints.arg_count = 2;
  joints.args[0] = joints.args[1] = 1.0;
  SupervisorOutput out = rig.Tick({joints});
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("in MANIPULATION the whole-body IK sets the joints"));
  out = rig.Request(delta_msg_CMD_ROLL);
  EXPECT_FALSE(out.mode.last_request_accepted);
}

bool Logged(const SupervisorOutput& out, const std::string& text) {
  for (const auto& l : out.log)
    if (l.text.find(text) != std::string::npos) return true;
  return false;
}

// Standing, the pad's dead-man held: the forward stick rolls at teleop.roll_pitch_rate (0.5
// rad/s at full stick), the yaw stick steers (0.3 rad/s); centred sticks leave it standing; the
// dead-man let go stops the roll, and so does a teleop stream that falls silent for 0.5 s.
TEST(SupervisorTeleopTest, TheSticksRollAStandingRobotAndLettingGoOrSilenceStopsIt) {
  StandingRig rig(1);
  rig.SendTeleop(true, 0.0, 0.0);
  SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_STANDING) << "centred sticks do not start a roll";
  rig.SendTeleop(true, 1.0, -0.5);
  out = rig.Tick();
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_ROLLING);
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0.5 rad/s pitch, -0.15 rad/s yaw"));
  rig.SendTeleop(false, 1.0, 0.0);
  out = rig.Tick();
  EXPECT_TRUE(Logged(out, "dead-man released, rolling stopped"));
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0 rad/s pitch, 0 rad/s yaw"));
  rig.SendTeleop(true, 0.4, 0.0);
  out = rig.Tick();
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0.2 rad/s pitch"));
  int silent_ticks = 0;
  while (!Logged(out, "failsafe: teleop silent") && silent_ticks < 200) out = rig.Tick(), ++silent_ticks;
  EXPECT_EQ(silent_ticks, 51) << "the first tick past 0.5 s without a sample";
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0 rad/s pitch"));
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_ROLLING) << "stopped where it is, still on its frames";
}

// Lying, or not yet armed, the sticks roll nothing and say so once.
TEST(SupervisorTeleopTest, TheSticksRollNothingBeforeTheRobotStands) {
  SupervisorRig rig;
  rig.SendTeleop(true, 1.0, 0.0);
  SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_FLYING) << "lying: no ground mode";
  EXPECT_TRUE(Logged(out, "teleop:")) << "the refusal is in the log";
  rig.SendTeleop(true, 1.0, 0.0);
  out = rig.Tick();
  EXPECT_FALSE(Logged(out, "teleop:")) << "said once, not at the stream's rate";
}

}  // namespace
}  // namespace delta::supervision

namespace delta::supervision {
namespace {

msg::ModeCommand RequestWith(delta_msg_ModeCommandKind kind, std::vector<double> args, uint32_t id = 0) {
  msg::ModeCommand r{};
  r.kind = kind;
  r.request_id = id;
  r.arg_count = static_cast<uint8_t>(args.size());
  std::copy(args.begin(), args.end(), r.args);
  return r;
}

msg::ModeCommand GraspRequest(std::vector<double> args) { return RequestWith(delta_msg_CMD_GRASP, std::move(args)); }

msg::ModeCommand JointsRequest(double q) {
  msg::ModeCommand r{};
  r.kind = delta_msg_CMD_JOINTS;
  r.arg_count = 2;
  r.args[0] = r.args[1] = q;
  return r;
}

std::vector<double> BoardJoints(const BoardDouble&, const SupervisorOutput& out) {
  return std::vector<double>(out.board->joint_target_rad, out.board->joint_target_rad + out.board->joint_count);
}

// On the ground before standing: a grasp by width closes the end links (joint targets folded
// past the standard shape), is held once the joint servos stay loaded, keeps the joints from
// other commands, is not released in the air, and releasing on the ground opens the links.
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
