// The launcher's safe stop against a fake supervisor and bridge over loopback DDS: what it asks
// for in each state, when it is done, and its bounds (short ones here).
#include "safe_stop.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"
#include "host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

class SafeStopTest : public ::testing::Test {
 protected:
  void Publish(delta_msg_FlightState fs, delta_msg_BoardArmState board) {
    msg::ModeState m{};
    m.flight_state = fs;
    m.board_arm = board;
    mode_.Write(m);
    msg::BoardStatus st{};
    st.link_up = true;
    st.arm_state_known = board != delta_msg_BOARD_UNKNOWN;
    st.armed = board == delta_msg_BOARD_ARMED || board == delta_msg_BOARD_FORCE_LANDING;
    status_.Write(st);
  }
  // The next request the safe stop sent, within 2 s (stepping it meanwhile, when given).
  bool NextRequest(delta_msg_ModeCommandKind* kind, tools::SafeStop* stepping = nullptr) {
    msg::ModeCommand c{};
    const bool got = WaitFor(
        [&] {
          if (stepping) stepping->Step(Now(), true);
          return requests_.TakeLatest(c);
        },
        2s);
    *kind = c.kind;
    return got;
  }
  // Steps until done or `timeout`; true when done.
  bool StepUntilDone(tools::SafeStop& s, std::chrono::milliseconds timeout, bool supervisor_alive = true) {
    return WaitFor([&] { return s.Step(Now(), supervisor_alive); }, timeout);
  }
  runtime::Participant p_{TestDds(), {"safe_stop_test", ""}};
  runtime::Writer<msg::ModeState> mode_{p_, msg::topic::kModeState, runtime::QosClass::kLatched};
  runtime::Writer<msg::BoardStatus> status_{p_, msg::topic::kBoardStatus, runtime::QosClass::kLatched};
  runtime::Reader<msg::ModeCommand> requests_{p_, msg::topic::kModeCommand, runtime::QosClass::kRequest};
  std::shared_ptr<spdlog::logger> log_ = runtime::MakeLogger("safe_stop_test");
};

TEST_F(SafeStopTest, HoveringItLandsAndIsDoneOnlyOnceTheBoardHasAcknowledgedArmOff) {
  tools::SafeStop stop(p_);
  Publish(delta_msg_FS_HOVER, delta_msg_BOARD_ARMED);
  ASSERT_TRUE(WaitFor([&] { return stop.Poll(), stop.NeedsSafeStop(); }, 5s));
  stop.Begin(Now(), true, log_);
  delta_msg_ModeCommandKind kind{};
  ASSERT_TRUE(NextRequest(&kind));
  EXPECT_EQ(kind, delta_msg_CMD_LAND);
  Publish(delta_msg_FS_ARM_OFF, delta_msg_BOARD_ARMED);
  EXPECT_FALSE(StepUntilDone(stop, 300ms)) << "ARM_OFF commanded, the board not yet disarmed: not done";
  Publish(delta_msg_FS_ARM_OFF, delta_msg_BOARD_DISARMED);
  ASSERT_TRUE(StepUntilDone(stop, 2s));
  EXPECT_TRUE(stop.safe());
  EXPECT_EQ(stop.outcome(), "supervisor in ARM_OFF, board disarmed (acknowledged)");
}

TEST_F(SafeStopTest, ALandingThatDoesNotEndInTimeIsForceLandedThenGivenUpAndSaidSo) {
  tools::SafeStop stop(p_, {.land_timeout_s = 0.3, .force_land_timeout_s = 0.3, .no_supervisor_wait_s = 0.3});
  Publish(delta_msg_FS_HOVER, delta_msg_BOARD_ARMED);
  ASSERT_TRUE(WaitFor([&] { return stop.Poll(), stop.NeedsSafeStop(); }, 5s));
  stop.Begin(Now(), true, log_);
  delta_msg_ModeCommandKind kind{};
  ASSERT_TRUE(NextRequest(&kind));
  EXPECT_EQ(kind, delta_msg_CMD_LAND);
  Publish(delta_msg_FS_LAND, delta_msg_BOARD_ARMED);
  EXPECT_FALSE(StepUntilDone(stop, 200ms));
  ASSERT_TRUE(NextRequest(&kind, &stop)) << "no FORCE_LAND after the landing timeout";
  EXPECT_EQ(kind, delta_msg_CMD_FORCE_LAND);
  ASSERT_TRUE(StepUntilDone(stop, 2s));
  EXPECT_FALSE(stop.safe());
  EXPECT_NE(stop.outcome().find("not confirmed safe"), std::string::npos) << stop.outcome();
}

TEST_F(SafeStopTest, ArmedOnTheGroundItHaltsAndWithoutASupervisorItWaitsBoundedly) {
  tools::SafeStop stop(p_, {.land_timeout_s = 5.0, .force_land_timeout_s = 5.0, .no_supervisor_wait_s = 0.3});
  Publish(delta_msg_FS_ARM_ON, delta_msg_BOARD_ARMED);
  ASSERT_TRUE(WaitFor([&] { return stop.Poll(), stop.NeedsSafeStop(); }, 5s));
  stop.Begin(Now(), true, log_);
  delta_msg_ModeCommandKind kind{};
  ASSERT_TRUE(NextRequest(&kind));
  EXPECT_EQ(kind, delta_msg_CMD_HALT);
  // The supervisor dies before it answers: nobody can disarm; the wait is bounded and said.
  ASSERT_TRUE(StepUntilDone(stop, 3s, false));
  EXPECT_FALSE(stop.safe());
  EXPECT_NE(stop.outcome().find("supervisor not running"), std::string::npos) << stop.outcome();
}

TEST_F(SafeStopTest, NothingToDoWhenDisarmedOrWhenNoSupervisorEverRan) {
  tools::SafeStop stop(p_);
  stop.Poll();
  EXPECT_FALSE(stop.NeedsSafeStop()) << "no supervisor has ever published: nothing was armed through this stack";
  Publish(delta_msg_FS_HOVER, delta_msg_BOARD_ARMED);
  ASSERT_TRUE(WaitFor([&] { return stop.Poll(), stop.NeedsSafeStop(); }, 5s));
  Publish(delta_msg_FS_ARM_OFF, delta_msg_BOARD_DISARMED);
  EXPECT_TRUE(WaitFor([&] { return stop.Poll(), !stop.NeedsSafeStop(); }, 5s));
}

}  // namespace
}  // namespace delta::testing
