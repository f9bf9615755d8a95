// The IK/teleop component in its own delta_host process, over DDS on loopback: fed a robot
// standing on link 1 in the wheel shape with the supervisor in MANIPULATION, it answers
// end-effector targets on delta/ik/status and moves its manipulation setpoints toward them.
#include <atomic>
#include <cmath>
#include <thread>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "delta/ik/ground_ik.hpp"
#include "delta/runtime/topic.hpp"
#include "host_fixture.hpp"
#include "recorded_stream.hpp"
#include "robot_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

class IkTeleopTest : public ::testing::Test {
 protected:
  IkTeleopTest()
      : host_(SpawnHost({"--component", "ik_teleop:ik_teleop"}, "ik_teleop")),
        p_(TestDds(), {"ik_teleop_test", ""}),
        state_(p_, msg::topic::kRobotState, runtime::QosClass::kStream),
        mode_(p_, msg::topic::kModeState, runtime::QosClass::kLatched),
        target_(p_, msg::topic::kEndEffectorTarget, runtime::QosClass::kRequest),
        setpoint_(p_, msg::topic::kManipulationSetpoint, runtime::QosClass::kCommand, {256}),
        status_(p_, msg::topic::kIkStatus, runtime::QosClass::kLatched) {
    const auto& d = DeltaRobot();
    const ik::PlanarChain chain(d);
    const ik::GroundIk ik(chain, 0, 2);
    const double pitch = ik.BaselinkPitch({0.0, d.standard_joint_angles_rad});
    const Eigen::Quaterniond q(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
    robot_.valid = true;
    robot_.health = delta_msg_EST_OK;
    robot_.q_WB[0] = q.w(), robot_.q_WB[1] = q.x(), robot_.q_WB[2] = q.y(), robot_.q_WB[3] = q.z();
    robot_.q_WC[0] = 1.0;
    robot_.joint_count = 2;
    robot_.joint_angle_rad[0] = robot_.joint_angle_rad[1] = d.standard_joint_angles_rad[0];
    robot_.contact_valid = true;
    robot_.contact_link = 0;
    SetMotion(delta_msg_MM_MANIPULATION);
    feeder_ = std::thread([this] {
      while (!stop_) {
        state_.Write(robot_);
        std::this_thread::sleep_for(10ms);
      }
    });
  }
  ~IkTeleopTest() override {
    stop_ = true;
    feeder_.join();
  }
  void SetMotion(delta_msg_MotionMode m) {
    msg::ModeState s{};
    s.flight_state = delta_msg_FS_ARM_ON;
    s.ground_mode = delta_msg_GM_ROLLING;
    s.motion_mode = m;
    mode_.Write(s);
  }
  bool WaitStatus(uint32_t id, msg::IkStatus* out) {
    return WaitFor([&] { return status_.TakeLatest(*out) && out->target_id == id; }, 5s);
  }
  void Send(uint32_t id, double x, double z) {
    msg::EndEffectorTarget t{};
    t.target_id = id;
    t.kind = delta_msg_EE_POSITION;
    t.frame = delta_msg_EE_FRAME_CONTACT;
    t.p_m[0] = x;
    t.p_m[2] = z;
    target_.Write(t);
  }

  std::unique_ptr<ChildProcess> host_;
  runtime::Participant p_;
  runtime::Writer<msg::RobotState> state_;
  runtime::Writer<msg::ModeState> mode_;
  runtime::Writer<msg::EndEffectorTarget> target_;
  runtime::Reader<msg::ManipulationSetpoint> setpoint_;
  runtime::Reader<msg::IkStatus> status_;
  msg::RobotState robot_{};
  std::atomic<bool> stop_{false};
  std::thread feeder_;
};

TEST_F(IkTeleopTest, ATargetIsAcceptedAndTheJointsMoveTowardItAtTheServoRate) {
  msg::ManipulationSetpoint first{};
  ASSERT_TRUE(WaitFor([&] { return setpoint_.TakeLatest(first); }, 10s)) << host_->Log();
  EXPECT_EQ(first.domain, delta_msg_MD_GROUND);
  EXPECT_NEAR(first.joint_target_rad[0], 2.0943951, 1e-6) << "holding where it stands";
  // The end effector where both joints at 1.8 rad put it: reachable.
  const ik::PlanarChain chain(DeltaRobot());
  const ik::GroundIk ik(chain, 0, 2);
  const Eigen::Vector2d goal = ik.EndEffector({0.0, Eigen::Vector2d(1.8, 1.8)});
  Send(1, goal.x(), goal.y());
  msg::IkStatus st{};
  ASSERT_TRUE(WaitStatus(1, &st)) << host_->Log();
  EXPECT_TRUE(st.target_accepted) << st.reason;
  EXPECT_TRUE(st.active);
  std::this_thread::sleep_for(1s);
  msg::ManipulationSetpoint later{};
  ASSERT_TRUE(setpoint_.TakeLatest(later));
  const double moved = std::abs(later.joint_target_rad[0] - first.joint_target_rad[0]) +
                       std::abs(later.joint_target_rad[1] - first.joint_target_rad[1]);
  EXPECT_GT(moved, 0.01) << "the joints move toward the target";
  EXPECT_LE(std::abs(later.joint_target_rad[0] - first.joint_target_rad[0]), 0.1755 * 1.6) << "servo rate, ~1.5 s";
}

TEST_F(IkTeleopTest, ATargetOutOfReachIsRefusedWithTheReasonAndLocomotionStopsTheSetpoints) {
  msg::ManipulationSetpoint sp{};
  ASSERT_TRUE(WaitFor([&] { return setpoint_.TakeLatest(sp); }, 10s)) << host_->Log();
  Send(2, 0.3, 2.5);
  msg::IkStatus st{};
  ASSERT_TRUE(WaitStatus(2, &st)) << host_->Log();
  EXPECT_FALSE(st.target_accepted);
  EXPECT_NE(std::string(st.reason).find("out of reach"), std::string::npos) << st.reason;
  // The CLI says the same in words.
  auto [rc, log] = RunCli({"ee", "0.3", "0", "2.5"});
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("delta ee: refused: target refused: target (0.300, 2.500) m out of reach"), std::string::npos)
      << log;
  SetMotion(delta_msg_MM_LOCOMOTION);
  ASSERT_TRUE(WaitFor([&] { return status_.TakeLatest(st) && !st.active; }, 5s));
  setpoint_.TakeLatest(sp);
  std::this_thread::sleep_for(200ms);
  EXPECT_FALSE(setpoint_.TakeLatest(sp)) << "no setpoints outside MANIPULATION";
}

}  // namespace
}  // namespace delta::testing

namespace delta::testing {
namespace {

// The joystick client against a recorded stream played in time through a FIFO: TeleopCommand at
// its fixed rate, and the chords as requests on the supervisor's request topic.
TEST(TeleopClientTest, PublishesAtItsRateAndSendsTheChordsAsRequests) {
  teleop::Fifo fifo("client");
  fifo.OpenReadWrite();
  runtime::Participant p(TestDds(), {"teleop_client_test", ""});
  runtime::Reader<msg::TeleopCommand> teleop(p, msg::topic::kTeleop, runtime::QosClass::kCommand, {512});
  runtime::Reader<msg::ModeCommand> requests(p, msg::topic::kModeCommand, runtime::QosClass::kRequest);
  std::vector<std::string> argv = {BinDir() + "/delta", "teleop",
                                   "--device",          fifo.path(),
                                   "--duration",        "3",
                                   "--domain",          std::to_string(TestDomainId()),
                                   "--partition",       TestDds().partition};
  ChildProcess client(argv, TempPath("teleop_client.log"));
  ASSERT_TRUE(WaitFor([&] { return requests.matched() > 0; }, 5s)) << client.Log();
  std::vector<runtime::Received<msg::TeleopCommand>> got;
  teleop.Take(got, 512);
  got.clear();
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& r : teleop::RecordedRecords("ps4_kernel_chords.txt")) {
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(r.time_ms));
    fifo.Write(r.bytes);
  }
  std::this_thread::sleep_until(t0 + 1s);
  teleop.Take(got, 512);
  EXPECT_GE(got.size(), 40u) << "50 Hz over 1 s, whatever the pad sends";
  EXPECT_LE(got.size(), 60u);
  for (const auto& g : got) EXPECT_FALSE(g.value.deadman) << "chords only: no dead-man";
  std::vector<delta_msg_ModeCommandKind> kinds;
  ASSERT_TRUE(WaitFor(
      [&] {
        std::vector<runtime::Received<msg::ModeCommand>> rs;
        requests.Take(rs, 16);
        for (const auto& r : rs) {
          EXPECT_STREQ(r.value.source, "teleop");
          kinds.push_back(r.value.kind);
        }
        return kinds.size() >= 2;
      },
      3s))
      << client.Log();
  EXPECT_EQ(kinds, (std::vector<delta_msg_ModeCommandKind>{delta_msg_CMD_TAKEOFF, delta_msg_CMD_LAND}));
  EXPECT_EQ(client.Wait(5s).value_or(-1), 0) << client.Log();
}

}  // namespace
}  // namespace delta::testing
