// The bridge's serial link and command frames in lockstep on a manual clock: the emulated board
// on the master side of a pty, stepped at 1 kHz by the test, the link on the slave side reading
// exactly the bytes the board wrote. No thread, no sleep: every figure is exact.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "delta/runtime/logging.hpp"
#include "delta/spinal/spinal_msgs.hpp"
#include "delta/spinal_bridge/command_frames.hpp"
#include "delta/spinal_bridge/serial_port.hpp"
#include "delta/spinal_bridge/spinal_link.hpp"
#include "emulated_spinal/spinal_emulator.hpp"

namespace delta::spinal_bridge {
namespace {

constexpr int64_t kMs = 1'000'000;

class LockstepLinkRig {
 public:
  LockstepLinkRig() : pty_(OpenPty()), link_(runtime::MakeLogger("spinal_link_test")) {
    fcntl(pty_.master, F_SETFL, fcntl(pty_.master, F_GETFL) | O_NONBLOCK);
    link_.Start(LinkConfig{pty_.slave_path, 921600, 0.5, 1.0, true});
    ToBoard();  // the sync query
  }
  ~LockstepLinkRig() { close(pty_.master); }

  // One millisecond: the board's firmware tick, then the bridge's step (every `bridge_every` ms)
  // with `command` if given.
  void Step(const std::optional<msg::ActuatorCommand>& command = std::nullopt) {
    now_ns += kMs;
    const auto bytes = board_.Step(now_ns, sensors_);
    ToHost(bytes);
    link_.LockstepWait({{"serial:" + pty_.slave_path + ":to_host", to_host_}});
    link_.Service(runtime::Time{now_ns});
    BoardData d = link_.Take(64);
    imu += d.imu.size();
    if (command) frames_.Send(*command, now_ns, link_.State().arm);
    link_.Flush();
    ToBoard();
  }
  void Run(int ms, const std::optional<msg::ActuatorCommand>& command = std::nullopt) {
    for (int i = 0; i < ms; ++i) Step(command);
  }
  void ForceLanding() {
    frames_.SendForceLanding();
    link_.Flush();
    ToBoard();
  }
  uint64_t to_board_counted() const {
    std::map<std::string, uint64_t> counts;
    link_.AddLockstepCounts(counts);
    return counts.at("serial:" + pty_.slave_path + ":to_board");
  }

  const sim::BoardOutputs& board() const { return board_.outputs(); }
  LinkState link() const { return link_.State(); }
  int64_t now_ns = 0;
  size_t imu = 0;
  uint64_t to_board_read = 0;
  std::vector<uint8_t> to_board_bytes;

 private:
  void ToHost(const std::vector<uint8_t>& bytes) {
    if (bytes.empty()) return;
    ASSERT_EQ(write(pty_.master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
    to_host_ += bytes.size();
  }
  // Everything the link wrote is in the pty already (its writes are synchronous).
  void ToBoard() {
    uint8_t buf[4096];
    for (ssize_t n; (n = read(pty_.master, buf, sizeof buf)) > 0;) {
      to_board_read += static_cast<uint64_t>(n);
      to_board_bytes.insert(to_board_bytes.end(), buf, buf + n);
      ToHost(board_.OnBytes(std::span<const uint8_t>(buf, static_cast<size_t>(n)), now_ns));
    }
  }
  PtyPair pty_;
  SpinalLink link_;
  CommandFrames frames_{
      link_, MotorSetup{26.5, 0.55, 0.9, 5.0, 25.2, {53.289280, 29.914980, -17.370407, 6.7802379, -0.95246872}}};
  sim::SpinalEmulator board_{3};
  sim::BoardSensors sensors_;
  uint64_t to_host_ = 0;
};

msg::ActuatorCommand Command(bool armed, double thrust_N) {
  msg::ActuatorCommand c{};
  c.armed = armed;
  c.rotor_count = 3;
  for (int i = 0; i < 3; ++i) c.thrust_N[i] = thrust_N;
  return c;
}

TEST(SpinalLinkLockstepTest, NegotiatesAndDeliversTheBoardsImuAt200HzExactly) {
  LockstepLinkRig rig;
  rig.Run(100);
  ASSERT_TRUE(rig.link().connected);
  const size_t before = rig.imu;
  rig.Run(1000);
  EXPECT_EQ(rig.imu - before, 200u) << "200 Hz, every sample, none dropped";
  EXPECT_EQ(rig.link().counters.dropped_samples, 0u);
  EXPECT_EQ(rig.link().decoder.header_checksum_errors + rig.link().decoder.body_checksum_errors, 0u);
  EXPECT_EQ(rig.to_board_counted(), rig.to_board_read) << "the lockstep ack counts every byte written";
}

TEST(SpinalLinkLockstepTest, ArmsOnTheFirstCommandAndTheAckIsTheLinksArmState) {
  LockstepLinkRig rig;
  rig.Run(100);
  EXPECT_FALSE(rig.link().arm.known) << "no ack yet since the link came up";
  rig.Step(Command(false, 0.0));
  EXPECT_FALSE(rig.link().arm.known) << "the board's ack is on the wire: the link reads it in the next step";
  rig.Step();
  EXPECT_TRUE(rig.link().arm.known) << "ARM_OFF sent as a level and acknowledged";
  EXPECT_FALSE(rig.link().arm.armed);
  rig.Step(Command(true, 6.0));
  EXPECT_TRUE(rig.board().armed) << "uav_info, motor_info and ARM_ON in one step";
  rig.Step(Command(true, 6.0));
  EXPECT_TRUE(rig.link().arm.armed);
  EXPECT_EQ(rig.link().arm.last_ack, spinal::FlightConfigCmd::kArmOn);
  rig.Run(10, Command(true, 6.0));
  ASSERT_EQ(rig.board().thrust_N.size(), 3u);
  EXPECT_NEAR(rig.board().thrust_N[0], 6.0, 0.5) << "the base thrust reaches the board's mixer";
  EXPECT_EQ(rig.to_board_counted(), rig.to_board_read);
}

TEST(SpinalLinkLockstepTest, ForceLandingIsAcknowledgedAsStillArmedUntilArmOff) {
  LockstepLinkRig rig;
  rig.Run(100);
  rig.Run(3, Command(true, 6.0));
  rig.ForceLanding();
  rig.Step();
  EXPECT_TRUE(rig.board().force_landing);
  EXPECT_TRUE(rig.link().arm.landing);
  EXPECT_TRUE(rig.link().arm.armed) << "a force-landing board still spins its motors";
  rig.Step(Command(false, 0.0));
  rig.Step();
  EXPECT_FALSE(rig.link().arm.armed);
  EXPECT_FALSE(rig.link().arm.landing);
  EXPECT_FALSE(rig.board().armed);
}

TEST(SpinalLinkLockstepTest, TheSameStepsWriteTheSameBytes) {
  auto run = [] {
    LockstepLinkRig rig;
    rig.Run(100);
    rig.Run(50, Command(true, 6.0));
    rig.Run(50, Command(false, 0.0));
    return rig.to_board_bytes;
  };
  const auto a = run(), b = run();
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace delta::spinal_bridge
