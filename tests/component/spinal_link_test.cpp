// The Spinal bridge component and the emulated board in separate processes over a pty.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include "delta/runtime/topic.hpp"
#include "host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

class SpinalLinkTest : public ::testing::Test {
 protected:
  std::unique_ptr<ChildProcess> StartBoard(const std::string& tag) {
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{BinDir() + "/delta_spinal_emulator", "--link", link_}, TempPath(tag + ".log"));
  }
  size_t ImuWithin(runtime::Reader<msg::ImuSample>& r, std::chrono::milliseconds window) {
    std::vector<runtime::Received<msg::ImuSample>> got;
    const auto until = std::chrono::steady_clock::now() + window;
    while (std::chrono::steady_clock::now() < until) {
      r.Take(got, 64);
      std::this_thread::sleep_for(2ms);
    }
    return got.size();
  }
  std::unique_ptr<ChildProcess> StartBridge(const std::string& tag) {
    return SpawnHost({"--component", "spinal_bridge:bridge", "-p", "bridge.device:=" + link_}, tag);
  }
  static bool ImuArrives(runtime::Reader<msg::ImuSample>& r) {
    return WaitFor(
        [&] {
          msg::ImuSample s;
          return r.TakeLatest(s);
        },
        10s);
  }
  // Armed, every rotor at `thrust_N` (0: the disarm command).
  static msg::ActuatorCommand Command(bool armed, double thrust_N) {
    msg::ActuatorCommand c{};
    c.armed = armed;
    c.rotor_count = 3;
    for (int i = 0; i < 3; ++i) c.thrust_N[i] = thrust_N;
    return c;
  }
  std::string link_ = TempPath("spinal_pty");
  runtime::Participant p_{TestDds(), {"test", ""}};
};

TEST_F(SpinalLinkTest, ImuReachesDdsAt200HzAndTheBridgeReconnectsWhenTheBoardReturns) {
  auto board = StartBoard("board1");
  ASSERT_TRUE(WaitFor([&] { return access(link_.c_str(), F_OK) == 0; }, 5s));
  runtime::Reader<msg::ImuSample> imu(p_, msg::topic::kImu, runtime::QosClass::kStream, {64});
  auto bridge = SpawnHost(
      {"--component", "spinal_bridge:bridge", "-p", "bridge.device:=" + link_, "-p", "bridge.reconnect_period_s:=0.2"},
      "bridge");
  ASSERT_TRUE(WaitFor([&] { return ImuWithin(imu, 100ms) > 0; }, 10s)) << bridge->Log();
  const size_t n = ImuWithin(imu, 1000ms);
  EXPECT_GE(n, 160u) << "IMU at 200 Hz";
  EXPECT_LE(n, 240u);
  board->Signal(SIGTERM);
  board->Wait(3s);
  ImuWithin(imu, 100ms);  // samples already in flight
  EXPECT_EQ(ImuWithin(imu, 300ms), 0u);
  auto board2 = StartBoard("board2");
  EXPECT_TRUE(WaitFor([&] { return ImuWithin(imu, 100ms) > 0; }, 5s)) << bridge->Log();
  EXPECT_THAT(bridge->Log(), HasSubstr("lost; reconnecting"));
}

TEST_F(SpinalLinkTest, CommandsArmTheBoardAndAStaleStreamForcesALanding) {
  auto board = StartBoard("board_arm");
  ASSERT_TRUE(WaitFor([&] { return access(link_.c_str(), F_OK) == 0; }, 5s));
  auto bridge = StartBridge("bridge_arm");
  runtime::Writer<msg::ActuatorCommand> cmd(p_, msg::topic::kBoardCommand, runtime::QosClass::kCommand);
  runtime::Reader<msg::ImuSample> imu(p_, msg::topic::kImu, runtime::QosClass::kStream);
  ASSERT_TRUE(ImuArrives(imu)) << bridge->Log();
  msg::ActuatorCommand c = Command(true, 6.0);
  for (int k = 0; k < 50; ++k) {
    cmd.Write(c);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_THAT(board->Log(), HasSubstr("board: ARMED"));
  EXPECT_THAT(board->Log(), ::testing::Not(HasSubstr("FORCE_LANDING")));
  // The supervisor stops: the bridge sends FORCE_LANDING after 200 ms, before the board's own
  // 500 ms failsafe.
  std::this_thread::sleep_for(1s);
  EXPECT_THAT(bridge->Log(), HasSubstr("FORCE_LANDING sent"));
  EXPECT_THAT(board->Log(), HasSubstr("FORCE_LANDING"));
  // A force-landing board is armed: the status must not say otherwise.
  runtime::Reader<msg::BoardStatus> status(p_, msg::topic::kBoardStatus, runtime::QosClass::kLatched);
  msg::BoardStatus st{};
  ASSERT_TRUE(WaitFor([&] { return status.TakeLatest(st); }, 2s));
  EXPECT_TRUE(st.force_landing);
  EXPECT_TRUE(st.armed) << "FORCE_LANDING's ack is not a disarm";
  EXPECT_TRUE(st.arm_state_known);
}

// The first fault drill (README "Fault drills") at the link level: the bridge dies while the board is armed, the board
// force-lands on its own, a new bridge starts with the supervisor saying disarmed. The new bridge
// does not know the board's state, says so, and sends ARM_OFF until the board acknowledges it.
TEST_F(SpinalLinkTest, ARestartedBridgeDisarmsTheBoardItFindsArmed) {
  auto board = StartBoard("board_restart");
  ASSERT_TRUE(WaitFor([&] { return access(link_.c_str(), F_OK) == 0; }, 5s));
  runtime::Writer<msg::ActuatorCommand> cmd(p_, msg::topic::kBoardCommand, runtime::QosClass::kCommand);
  runtime::Reader<msg::ImuSample> imu(p_, msg::topic::kImu, runtime::QosClass::kStream);
  runtime::Reader<msg::BoardStatus> status(p_, msg::topic::kBoardStatus, runtime::QosClass::kLatched);
  msg::ActuatorCommand c = Command(true, 6.0);
  {
    auto bridge = StartBridge("bridge_first");
    ASSERT_TRUE(ImuArrives(imu)) << bridge->Log();
    for (int k = 0; k < 50; ++k) {
      cmd.Write(c);
      std::this_thread::sleep_for(20ms);
    }
    ASSERT_THAT(board->Log(), HasSubstr("board: ARMED"));
    bridge->Signal(SIGKILL);
    bridge->Wait(3s);
  }
  // The board's own 500 ms failsafe: still armed, landing at its force-landing thrust.
  ASSERT_TRUE(WaitFor([&] { return board->Log().find("FORCE_LANDING") != std::string::npos; }, 3s)) << board->Log();
  auto bridge2 = StartBridge("bridge_second");
  ASSERT_TRUE(ImuArrives(imu)) << bridge2->Log();
  msg::BoardStatus st{};
  c = Command(false, 0.0);
  bool saw_unknown = false;
  const bool disarmed = WaitFor(
      [&] {
        cmd.Write(c);
        std::this_thread::sleep_for(20ms);
        if (!status.TakeLatest(st)) return false;
        saw_unknown = saw_unknown || (st.link_up && !st.arm_state_known);
        return st.arm_state_known && !st.armed;
      },
      5s);
  EXPECT_TRUE(disarmed) << "known " << st.arm_state_known << " armed " << st.armed << "\n" << bridge2->Log();
  EXPECT_THAT(board->Log(), HasSubstr("board: DISARMED"));
}

TEST_F(SpinalLinkTest, LineNoiseIsSkippedAndTheStreamKeepsItsRate) {
  ChildProcess sim({BinDir() + "/delta_sim", "--link", link_, "--speed", "1", "--seconds", "20", "--inject-garbage-hz",
                    "50", "--domain", std::to_string(TestDomainId()), "--partition", TestDds().partition},
                   TempPath("noisy_sim.log"));
  ASSERT_TRUE(WaitFor([&] { return access(link_.c_str(), F_OK) == 0; }, 10s));
  runtime::Reader<msg::ImuSample> imu(p_, msg::topic::kImu, runtime::QosClass::kStream, {64});
  runtime::Reader<msg::BoardStatus> status(p_, msg::topic::kBoardStatus, runtime::QosClass::kLatched);
  auto bridge = StartBridge("noisy_bridge");
  ASSERT_TRUE(WaitFor([&] { return ImuWithin(imu, 100ms) > 0; }, 10s)) << bridge->Log();
  const size_t n = ImuWithin(imu, 2000ms);
  EXPECT_GE(n, 2 * 160u) << "50 bursts of garbage per second cost at most a few frames";
  msg::BoardStatus st{};
  ASSERT_TRUE(WaitFor([&] { return status.TakeLatest(st) && st.garbage_bytes > 0; }, 3s));
  EXPECT_GT(st.garbage_bytes + st.checksum_errors, 50u);
}

}  // namespace
}  // namespace delta::testing
