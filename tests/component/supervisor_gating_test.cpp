// The supervisor is the only path to the board: a mode_supervisor in its own delta_host process,
// fed over DDS by a fake estimator and fake allocators from this process.
#include <atomic>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "delta/runtime/topic.hpp"
#include "host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

enum class FakeBoard { kDisarmed, kUnknown, kArmed, kForceLanding };

class SupervisorGatingTest : public ::testing::Test {
 protected:
  explicit SupervisorGatingTest(FakeBoard initial = FakeBoard::kDisarmed)
      : fake_board_(initial),
        host_(SpawnHost({"--component", "mode_supervisor:mode_supervisor"}, "gating_supervisor")),
        p_(TestDds(), {"gating", ""}),
        state_(p_, msg::topic::kRobotState, runtime::QosClass::kStream),
        flight_(p_, msg::topic::kFlightCommand, runtime::QosClass::kStream),
        ground_(p_, msg::topic::kGroundCommand, runtime::QosClass::kStream),
        request_(p_, msg::topic::kModeCommand, runtime::QosClass::kRequest),
        status_(p_, msg::topic::kBoardStatus, runtime::QosClass::kLatched),
        battery_(p_, msg::topic::kBattery, runtime::QosClass::kStream),
        servos_(p_, msg::topic::kServoStates, runtime::QosClass::kStream),
        board_(p_, msg::topic::kBoardCommand, runtime::QosClass::kCommand, {256}),
        mode_(p_, msg::topic::kModeState, runtime::QosClass::kLatched) {
    feeder_ = std::thread([this] {
      // A healthy robot on the ground, a flight allocator asking for 10 N and a ground allocator
      // asking for 19 N on every rotor, both at 100 Hz; the board's link up, a charged battery.
      while (!stop_) {
        msg::BoardStatus bs{};
        bs.link_up = true;
        const FakeBoard fb = fake_board_.load();
        bs.arm_state_known = fb != FakeBoard::kUnknown;
        bs.armed = fb == FakeBoard::kArmed || fb == FakeBoard::kForceLanding;
        bs.force_landing = fb == FakeBoard::kForceLanding;
        status_.Write(bs);
        msg::BatteryState b{};
        b.voltage_valid = true;
        b.voltage_V = 24.0;
        battery_.Write(b);
        msg::RobotState s{};
        s.valid = true;
        s.health = delta_msg_EST_OK;
        s.q_WC[0] = 1.0;
        s.joint_count = 2;
        s.gimbal_count = 3;
        state_.Write(s);
        // The two joint servos, loaded as the test says (the grasp's watch).
        msg::ServoStates sv{};
        for (uint8_t j = 0; j < 2; ++j) {
          auto& o = sv.servos[sv.count++];
          o.index = static_cast<uint8_t>(2 * j + 1);
          o.kind = delta_msg_SERVO_JOINT;
          o.link = j;
          o.angle_rad = 1.8;
          o.load_frac = joint_load_.load();
        }
        servos_.Write(sv);
        for (auto* w : {&flight_, &ground_}) {
          if (w == &ground_ && ground_dead_) continue;
          msg::ActuatorCommand c{};
          const bool flight = w == &flight_;
          c.allocator = flight ? delta_msg_ALLOC_FLIGHT : delta_msg_ALLOC_GROUND;
          const bool fail = flight && (failing_ || failures_left_ > 0);
          if (flight && failures_left_ > 0) --failures_left_;
          c.solver_ok = !fail;
          c.stage = fail ? delta_msg_STAGE_LINEAR : delta_msg_STAGE_FAST;
          c.rotor_count = 3;
          for (int i = 0; i < 3; ++i) c.thrust_N[i] = flight ? 10.0 : 19.0;
          w->Write(c);
        }
        std::this_thread::sleep_for(10ms);
      }
    });
  }
  ~SupervisorGatingTest() override {
    stop_ = true;
    feeder_.join();
  }
  void Request(delta_msg_ModeCommandKind k) {
    msg::ModeCommand c{};
    c.request_id = ++id_;
    c.kind = k;
    request_.Write(c);
  }
  // Arms as a user would: the supervisor refuses ARM until the fed robot state has reached it
  // (DDS discovery of the test's writer can lag the mode state on a loaded machine), so the
  // request is repeated, at most 5 times a second apart.
  bool Arm() {
    for (int attempt = 0; attempt < 5; ++attempt) {
      Request(delta_msg_CMD_ARM);
      msg::ModeState m{};
      if (WaitFor([&] { return mode_.TakeLatest(m) && m.flight_state == delta_msg_FS_ARM_ON; }, 1s)) return true;
    }
    return false;
  }
  bool WaitMode(delta_msg_FlightState want, msg::ModeState* seen = nullptr) {
    msg::ModeState m{};
    const bool ok = WaitFor([&] { return mode_.TakeLatest(m) && m.flight_state == want; }, 5s);
    if (seen) *seen = m;
    return ok;
  }
  // Board commands received in the next `d`: the largest thrust and whether any was armed.
  std::pair<double, bool> Observe(std::chrono::milliseconds d) {
    std::vector<runtime::Received<msg::ActuatorCommand>> got;
    double max_thrust = -1;
    bool armed = false;
    for (const auto until = std::chrono::steady_clock::now() + d; std::chrono::steady_clock::now() < until;) {
      got.clear();
      board_.Take(got, 256);
      for (const auto& c : got) {
        for (int i = 0; i < c.value.rotor_count; ++i) max_thrust = std::max(max_thrust, c.value.thrust_N[i]);
        armed = armed || c.value.armed;
      }
      std::this_thread::sleep_for(5ms);
    }
    return {max_thrust, armed};
  }

  // What the fed board status says (the bridge's report of the board's acknowledgements).
  std::atomic<FakeBoard> fake_board_;
  std::unique_ptr<ChildProcess> host_;
  runtime::Participant p_;
  runtime::Writer<msg::RobotState> state_;
  runtime::Writer<msg::ActuatorCommand> flight_, ground_;
  runtime::Writer<msg::ModeCommand> request_;
  runtime::Writer<msg::BoardStatus> status_;
  runtime::Writer<msg::BatteryState> battery_;
  runtime::Writer<msg::ServoStates> servos_;
  runtime::Reader<msg::ActuatorCommand> board_;
  runtime::Reader<msg::ModeState> mode_;
  std::atomic<bool> stop_{false}, failing_{false};
  std::atomic<int> failures_left_{0};
  std::atomic<bool> ground_dead_{false};
  std::atomic<double> joint_load_{0.0};
  std::thread feeder_;
  uint32_t id_ = 0;
};

TEST_F(SupervisorGatingTest, NoAllocatorReachesTheBoardUnlessItIsTheActiveOne) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  auto [idle_thrust, idle_armed] = Observe(500ms);
  EXPECT_EQ(idle_thrust, 0.0) << "disarmed: zero thrust whatever the allocators say";
  EXPECT_FALSE(idle_armed);
  ASSERT_TRUE(Arm()) << host_->Log();
  auto [armed_thrust, armed] = Observe(300ms);
  EXPECT_EQ(armed_thrust, 0.0) << "armed on the ground: idle, not the flight allocator's 10 N";
  EXPECT_TRUE(armed);
  Request(delta_msg_CMD_TAKEOFF);
  ASSERT_TRUE(WaitMode(delta_msg_FS_TAKEOFF)) << host_->Log();
  auto [flying_thrust, flying_armed] = Observe(500ms);
  EXPECT_EQ(flying_thrust, 10.0) << "flying: the flight allocator's numbers, never the ground allocator's 19 N";
  EXPECT_TRUE(flying_armed);
}

// The reported case: the flight allocator failing on every tick on the ground must not be armed
// (its failure count then tripped the failsafe the instant TAKEOFF began).
TEST_F(SupervisorGatingTest, ArmIsRefusedWhileTheFlightAllocatorDoesNotSolve) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  failing_ = true;
  std::this_thread::sleep_for(300ms);
  msg::ModeState m{};
  ASSERT_TRUE(WaitFor(
      [&] {
        Request(delta_msg_CMD_ARM);
        std::this_thread::sleep_for(200ms);
        return mode_.TakeLatest(m) && m.last_request_id == id_ && !m.last_request_accepted &&
               std::string(m.last_request_error).find("allocator") != std::string::npos;
      },
      5s))
      << m.last_request_error << "\n"
      << host_->Log();
  EXPECT_EQ(std::string(m.last_request_error),
            "arm: pre-arm check failed: allocator: the flight allocator does not solve for this shape (stage "
            "STAGE_LINEAR, solver failed)");
  EXPECT_EQ(m.flight_state, delta_msg_FS_ARM_OFF);
  failing_ = false;
  EXPECT_TRUE(Arm()) << host_->Log();
}

// One failed solve is ridden out on the fallback stage; a run of them force-lands and says why.
TEST_F(SupervisorGatingTest, RepeatedAllocationFailuresForceALanding) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  ASSERT_TRUE(Arm()) << host_->Log();
  Request(delta_msg_CMD_TAKEOFF);
  ASSERT_TRUE(WaitMode(delta_msg_FS_TAKEOFF)) << host_->Log();
  failures_left_ = 4;
  std::this_thread::sleep_for(300ms);
  msg::ModeState m{};
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m); }, 1s));
  EXPECT_EQ(m.flight_state, delta_msg_FS_TAKEOFF)
      << "a short run of fallbacks is tolerated: " << m.last_transition_reason;
  failing_ = true;
  ASSERT_TRUE(WaitMode(delta_msg_FS_FORCE_LANDING, &m)) << host_->Log();
  EXPECT_STREQ(m.last_transition_reason, "failsafe: flight allocation failed 10 times in a row");
}

// `delta cmd` as a user types it: bad numbers are caught by the CLI, bad requests are refused by
// the supervisor with the reason, nothing is clamped.
TEST_F(SupervisorGatingTest, BadCommandsAreRefusedWithTheReason) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  auto [rc1, log1] = RunCli({"cmd", "goto", "1", "x", "1"});
  EXPECT_EQ(rc1, 2) << log1;
  EXPECT_NE(log1.find("argument 2 'x' is not a number"), std::string::npos) << log1;
  auto [rc2, log2] = RunCli({"cmd", "joints", "2.5", "0"});
  EXPECT_EQ(rc2, 1) << log2;
  EXPECT_NE(log2.find("joints: q1 = 2.5 rad outside the joint limits"), std::string::npos) << log2;
  auto [rc3, log3] = RunCli({"cmd", "joints", "1.0"});
  EXPECT_EQ(rc3, 1) << log3;
  EXPECT_NE(log3.find("joints: 2 angles expected, got 1"), std::string::npos) << log3;
  auto [rc4, log4] = RunCli({"cmd", "goto", "0", "0", "1"});
  EXPECT_EQ(rc4, 1) << log4;
  EXPECT_NE(log4.find("goto: only while hovering"), std::string::npos) << log4;
  auto [rc5, log5] = RunCli({"cmd", "joints", "1.0", "2.0"});
  EXPECT_EQ(rc5, 0) << "on the ground a shape change is allowed: " << log5;
  // The README's own command: 2.0944 is 2pi/3 as printed (within 1e-4 rad of the limit).
  auto [rc6, log6] = RunCli({"cmd", "joints", "0", "2.0944"});
  EXPECT_EQ(rc6, 0) << log6;
  auto [rc7, log7] = RunCli({"cmd", "joints", "0", "2.0946"});
  EXPECT_EQ(rc7, 1) << log7;
  EXPECT_NE(log7.find("joints: q2 = 2.0946 rad outside the joint limits [-3.14159265, 2.0943951] (within 0.0001 rad of "
                      "a limit counts as the limit)"),
            std::string::npos)
      << log7;
  auto [rc8, log8] = RunCli({"cmd", "joints", "standard"});
  EXPECT_EQ(rc8, 0) << log8;
  auto [rc9, log9] = RunCli({"cmd", "joints", "wheel"});
  EXPECT_EQ(rc9, 2) << log9;
  EXPECT_NE(log9.find("no shape 'wheel'"), std::string::npos) << log9;
  EXPECT_NE(log9.find("named shapes: standard, open, square"), std::string::npos) << log9;
}

// STANDING: armed on the ground, `stand` hands the board to the ground allocator (19 N here, the
// flight allocator's 10 N never) and publishes the rising baselink roll; when the ground
// allocator's stream stops, the motors stop and the mode state says why.
TEST_F(SupervisorGatingTest, StandHandsTheBoardToTheGroundAllocatorAndStopsWhenItDies) {
  runtime::Reader<msg::PoseSetpoint> setpoint(p_, msg::topic::kSetpoint, runtime::QosClass::kCommand, {256});
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  ASSERT_TRUE(Arm()) << host_->Log();
  Request(delta_msg_CMD_STAND);
  msg::ModeState m{};
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.ground_mode == delta_msg_GM_STANDING; }, 5s))
      << host_->Log();
  EXPECT_EQ(m.active_allocator, delta_msg_ALLOC_GROUND);
  auto [thrust, armed] = Observe(400ms);
  EXPECT_EQ(thrust, 19.0) << "the ground allocator's numbers reach the board";
  EXPECT_TRUE(armed);
  std::vector<runtime::Received<msg::PoseSetpoint>> sps;
  setpoint.Take(sps, 256);
  ASSERT_GT(sps.size(), 10u);
  EXPECT_TRUE(sps.back().value.baselink_rpy_valid);
  EXPECT_GT(sps.back().value.rpy_WB_rad[0], sps.front().value.rpy_WB_rad[0]) << "the stand-up roll target rises";
  EXPECT_LT(sps.back().value.rpy_WB_rad[0], M_PI / 2);
  ground_dead_ = true;
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF, &m)) << host_->Log();
  EXPECT_STREQ(m.last_transition_reason, "failsafe: ground allocator command stale, motors stopped on the ground");
  EXPECT_EQ(m.ground_mode, delta_msg_GM_FLYING);
}

// Ground requests out of order or out of range are refused with the reason, never clamped.
TEST_F(SupervisorGatingTest, GroundRequestsOutOfOrderOrRangeAreRefusedWithTheReason) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  auto [rc0, log0] = RunCli({"cmd", "stand"});
  EXPECT_EQ(rc0, 1) << log0;
  EXPECT_NE(log0.find("stand: arm first"), std::string::npos) << log0;
  ASSERT_TRUE(Arm()) << host_->Log();
  auto [rc1, log1] = RunCli({"cmd", "roll", "0.5"});
  EXPECT_EQ(rc1, 1) << log1;
  EXPECT_NE(log1.find("roll: stand first"), std::string::npos) << log1;
  auto [rc2, log2] = RunCli({"cmd", "roll", "5", "0"});
  EXPECT_EQ(rc2, 1) << log2;
  EXPECT_NE(log2.find("roll: pitch rate 5 rad/s outside +-1 rad/s"), std::string::npos) << log2;
  auto [rc3, log3] = RunCli({"cmd", "fly"});
  EXPECT_EQ(rc3, 1) << log3;
  EXPECT_NE(log3.find("fly: already flying"), std::string::npos) << log3;
  // Manipulation needs the robot standing on an end link (or hovering); roll and joints are then
  // refused (SupervisorManipulationTest).
  auto [rc4, log4] = RunCli({"cmd", "manipulation"});
  EXPECT_EQ(rc4, 1) << log4;
  EXPECT_NE(log4.find("manipulation: stand on the ground or hover first"), std::string::npos) << log4;
  auto [rc6, log6] = RunCli({"cmd", "roll"});
  EXPECT_EQ(rc6, 2) << "roll needs its rate: " << log6;
}

}  // namespace
}  // namespace delta::testing

namespace delta::testing {
namespace {

// The board force-landing (its failsafe, or the bridge's on a stale stream) ignores thrust
// commands: a supervisor still in TAKEOFF would disagree with it. It follows.
TEST_F(SupervisorGatingTest, ABoardForceLandingInFlightIsFollowed) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  ASSERT_TRUE(Arm()) << host_->Log();
  Request(delta_msg_CMD_TAKEOFF);
  ASSERT_TRUE(WaitMode(delta_msg_FS_TAKEOFF)) << host_->Log();
  fake_board_ = FakeBoard::kForceLanding;
  msg::ModeState m{};
  ASSERT_TRUE(WaitMode(delta_msg_FS_FORCE_LANDING, &m)) << host_->Log();
  EXPECT_STREQ(m.last_transition_reason,
               "failsafe: the board is force landing (its own failsafe or the bridge's); following it");
  EXPECT_EQ(m.board_arm, delta_msg_BOARD_FORCE_LANDING);
}

// Until the bridge has seen ARM_OFF acknowledged, ARM_OFF is only what the supervisor commands:
// the mode state says so and ARM is refused naming the board.
// A grasp over DDS: the closing angles reach the board, the grasp is held once the joint
// servos report the load, its state and the object's mass are in the mode state, and release
// opens the links again; a release with nothing held is refused with the reason.
TEST_F(SupervisorGatingTest, AGraspClosesOnTheServosLoadAndReleaseOpens) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  msg::ModeCommand c{};
  c.request_id = ++id_;
  c.kind = delta_msg_CMD_GRASP;
  c.arg_count = 4;
  c.args[0] = delta_msg_GRASP_BY_JOINTS;
  c.args[1] = c.args[2] = 1.9;
  c.args[3] = 0.2;
  request_.Write(c);
  msg::ModeState m{};
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.last_request_id == c.request_id; }, 5s)) << host_->Log();
  ASSERT_TRUE(m.last_request_accepted) << m.last_request_error;
  EXPECT_EQ(m.grasp_state, delta_msg_GRASP_CLOSING) << m.grasp_status;
  std::vector<runtime::Received<msg::ActuatorCommand>> got;
  ASSERT_TRUE(WaitFor(
      [&] {
        got.clear();
        board_.Take(got, 256);
        return !got.empty() && got.back().value.joint_targets_valid && got.back().value.joint_target_rad[0] == 1.9;
      },
      2s));
  joint_load_ = 0.4;
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.grasp_state == delta_msg_GRASP_HELD; }, 3s))
      << m.grasp_status;
  EXPECT_DOUBLE_EQ(m.grasp_mass_kg, 0.2);
  Request(delta_msg_CMD_RELEASE);
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.last_request_id == id_; }, 5s));
  EXPECT_TRUE(m.last_request_accepted) << m.last_request_error;
  EXPECT_EQ(m.grasp_state, delta_msg_GRASP_OPEN);
  Request(delta_msg_CMD_RELEASE);
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.last_request_id == id_; }, 5s));
  EXPECT_FALSE(m.last_request_accepted);
  EXPECT_STREQ(m.last_request_error, "release: nothing is grasped");
}

// The magnet's driver joins late and still learns the state (latched), then follows `delta cmd
// magnet`; an off in flight that is not a hand-over is refused by the CLI's answer.
TEST_F(SupervisorGatingTest, TheMagnetsDriverGetsTheStateLateAndEveryChange) {
  ASSERT_TRUE(WaitMode(delta_msg_FS_ARM_OFF)) << host_->Log();
  runtime::Reader<msg::MagnetCommand> driver(p_, msg::topic::kMagnetCommand, runtime::QosClass::kLatched);
  msg::MagnetCommand c{};
  ASSERT_TRUE(WaitFor([&] { return driver.TakeLatest(c); }, 3s)) << "the start's command, kept for late joiners";
  EXPECT_FALSE(c.on);
  auto [rc, log] = RunCli({"cmd", "magnet", "on", "0.1"});
  ASSERT_EQ(rc, 0) << log;
  ASSERT_TRUE(WaitFor([&] { return driver.TakeLatest(c) && c.on; }, 3s));
  msg::ModeState m{};
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.magnet_on; }, 3s));
  EXPECT_DOUBLE_EQ(m.magnet_mass_kg, 0.1);
  auto [rc_bad, log_bad] = RunCli({"cmd", "magnet", "of"});
  EXPECT_NE(rc_bad, 0);
  EXPECT_NE(log_bad.find("magnet: on, off or off handover expected"), std::string::npos) << log_bad;
  auto [rc_off, log_off] = RunCli({"cmd", "magnet", "off"});
  ASSERT_EQ(rc_off, 0) << log_off << "\non the ground, off needs no hand-over";
  ASSERT_TRUE(WaitFor([&] { return driver.TakeLatest(c) && !c.on; }, 3s));
}

TEST_F(SupervisorGatingTest, ArmOffIsNotShownAsSafeWhileTheBoardStateIsUnknown) {
  fake_board_ = FakeBoard::kUnknown;
  msg::ModeState m{};
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.board_arm == delta_msg_BOARD_UNKNOWN; }, 5s))
      << host_->Log();
  EXPECT_EQ(m.flight_state, delta_msg_FS_ARM_OFF);
  EXPECT_NE(std::string(m.last_transition_reason).find("board not confirmed disarmed (BOARD_UNKNOWN)"),
            std::string::npos)
      << m.last_transition_reason;
  // BOARD_UNKNOWN is also what the supervisor shows before the fake board's first status has
  // reached it ("no status from the Spinal bridge"): ask again until the status is the reason.
  ASSERT_TRUE(WaitFor(
      [&] {
        Request(delta_msg_CMD_ARM);
        std::this_thread::sleep_for(200ms);
        return mode_.TakeLatest(m) && m.last_request_id == id_ && !m.last_request_accepted &&
               std::string(m.last_request_error).find("no status from the Spinal bridge") == std::string::npos;
      },
      5s))
      << host_->Log();
  EXPECT_EQ(std::string(m.last_request_error),
            "arm: pre-arm check failed: board: arm state unknown (no ARM_OFF acknowledged since the bridge started; it "
            "is re-sent at 2 Hz)");
  fake_board_ = FakeBoard::kDisarmed;
  ASSERT_TRUE(WaitFor([&] { return mode_.TakeLatest(m) && m.board_arm == delta_msg_BOARD_DISARMED; }, 5s));
  EXPECT_EQ(std::string(m.last_transition_reason).find("board not confirmed"), std::string::npos)
      << m.last_transition_reason;
  EXPECT_TRUE(Arm()) << host_->Log();
}

class SupervisorRestartTest : public SupervisorGatingTest {
 public:
  SupervisorRestartTest() : SupervisorGatingTest(FakeBoard::kForceLanding) {}
};

// A supervisor (re)started while the board is armed (its predecessor died in flight): it must
// not command "disarmed" (the robot would drop); it force-lands and disarms only at rest (no IMU
// at rest here: it keeps force landing and sends nothing).
TEST_F(SupervisorRestartTest, ASupervisorStartingOverAnArmedBoardForceLandsInsteadOfDisarming) {
  msg::ModeState m{};
  ASSERT_TRUE(WaitMode(delta_msg_FS_FORCE_LANDING, &m)) << host_->Log();
  EXPECT_STREQ(m.last_transition_reason,
               "board found force landing at supervisor start-up: force landing, disarm at rest");
  auto [thrust, armed] = Observe(1000ms);
  EXPECT_EQ(thrust, -1.0) << "no board command at all while force landing (armed " << armed << ")";
  mode_.TakeLatest(m);
  EXPECT_EQ(m.flight_state, delta_msg_FS_FORCE_LANDING);
}

}  // namespace
}  // namespace delta::testing
