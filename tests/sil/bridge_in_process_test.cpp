// The Spinal bridge component in this process (its executor, its I/O thread, the host's
// housekeeping and Cyclone's threads) against the emulated board on a pty served by a test
// thread: the bridge's threads are exercised where ThreadSanitizer sees them all (./delta
// sanitize runs this under TSan). IMU reaches DDS, an armed stream arms the board, a stale one
// force-lands it, a disarmed one disarms it and the status says so.
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "delta/components/register_all.hpp"
#include "delta/runtime/host.hpp"
#include "delta/runtime/topic.hpp"
#include "delta/spinal_bridge/serial_port.hpp"
#include "emulated_spinal/spinal_emulator.hpp"
#include "test_domain.hpp"

namespace delta::sim {
namespace {

using namespace std::chrono_literals;

template <class F>
bool WaitUntil(F f, std::chrono::milliseconds timeout) {
  for (const auto until = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < until;) {
    if (f()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

// The board at 1 kHz on the master side of a pty.
class BoardThread {
 public:
  // `wrong_md5_topic`: announced with a wrong md5 (a board with other message definitions).
  explicit BoardThread(const std::string& wrong_md5_topic = "") : pty_(spinal_bridge::OpenPty()) {
    if (!wrong_md5_topic.empty() && !board_.AnnounceMd5(wrong_md5_topic, "0123456789abcdef0123456789abcdef")) {
      throw std::runtime_error("no board topic " + wrong_md5_topic);
    }
    fcntl(pty_.master, F_SETFL, fcntl(pty_.master, F_GETFL) | O_NONBLOCK);
    thread_ = std::thread([this] { Run(); });
  }
  ~BoardThread() {
    stop_ = true;
    thread_.join();
    close(pty_.master);
  }
  const std::string& device() const { return pty_.slave_path; }
  bool armed() const { return armed_; }
  bool force_landing() const { return force_landing_; }

 private:
  void Run() {
    uint8_t buf[4096];
    const auto t0 = std::chrono::steady_clock::now();
    while (!stop_) {
      const int64_t now =
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
      std::vector<uint8_t> out;
      for (ssize_t n; (n = read(pty_.master, buf, sizeof buf)) > 0;) {
        const auto reply = board_.OnBytes(std::span<const uint8_t>(buf, static_cast<size_t>(n)), now);
        out.insert(out.end(), reply.begin(), reply.end());
      }
      const auto step = board_.Step(now, sensors_);
      out.insert(out.end(), step.begin(), step.end());
      if (!out.empty()) {
        const ssize_t w = write(pty_.master, out.data(), out.size());
        (void)w;  // nobody on the pty yet
      }
      armed_ = board_.outputs().armed;
      force_landing_ = board_.outputs().force_landing;
      std::this_thread::sleep_for(1ms);
    }
  }
  spinal_bridge::PtyPair pty_;
  SpinalEmulator board_{3};
  BoardSensors sensors_;
  std::atomic<bool> stop_{false}, armed_{false}, force_landing_{false};
  std::thread thread_;
};

runtime::HostOptions BridgeOn(const BoardThread& board) {
  runtime::HostOptions o;
  o.process = "bridge_in_process";
  o.components = {{"spinal_bridge", "bridge"}};
  o.overrides = {"bridge.device:=" + board.device(), "bridge.reconnect_period_s:=0.1"};
  return o;
}

TEST(BridgeInProcessTest, ArmsForceLandsAndDisarmsTheBoardAcrossItsThreads) {
  BoardThread board;
  runtime::ComponentRegistry registry;
  components::RegisterAll(registry);
  const auto dds = testing::TestDds();
  runtime::Host host(BridgeOn(board), registry, dds);
  host.Start();
  runtime::Participant p(dds, {"bridge_in_process_test", ""});
  runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, runtime::QosClass::kStream);
  runtime::Reader<msg::BoardStatus> status(p, msg::topic::kBoardStatus, runtime::QosClass::kLatched);
  runtime::Writer<msg::ActuatorCommand> command(p, msg::topic::kBoardCommand, runtime::QosClass::kCommand);
  msg::ImuSample s{};
  ASSERT_TRUE(WaitUntil([&] { return imu.TakeLatest(s); }, 10s)) << "no IMU from the bridge";
  EXPECT_NEAR(s.acc_mps2[2], 9.80665, 1e-3);
  msg::ActuatorCommand c{};
  c.rotor_count = 3;
  c.armed = true;
  for (int i = 0; i < 3; ++i) c.thrust_N[i] = 6.0;
  auto stream = [&](const msg::ActuatorCommand& cmd, std::chrono::milliseconds d) {
    for (const auto until = std::chrono::steady_clock::now() + d; std::chrono::steady_clock::now() < until;) {
      command.Write(cmd);
      std::this_thread::sleep_for(10ms);
    }
  };
  stream(c, 1000ms);
  EXPECT_TRUE(board.armed());
  EXPECT_FALSE(board.force_landing());
  // The stream stops: the bridge force-lands the board after 200 ms.
  EXPECT_TRUE(WaitUntil([&] { return board.force_landing(); }, 450ms)) << "the board's own failsafe would take 500 ms";
  c.armed = false;
  for (auto& t : c.thrust_N) t = 0.0;
  stream(c, 1000ms);
  EXPECT_FALSE(board.armed());
  msg::BoardStatus st{};
  ASSERT_TRUE(WaitUntil([&] { return status.TakeLatest(st) && st.arm_state_known && !st.armed; }, 2s))
      << "status: armed " << st.armed;
  EXPECT_TRUE(st.link_up);
  EXPECT_EQ(st.refused_topics, 0u);
  EXPECT_GE(st.command_gap_s, 0.0) << "the first command went out";
  host.RequestStop();
  host.Join();
}

// A board that announces its IMU with another md5: the refusal is in the status for the user
// (and the supervisor's pre-arm check), not only in the bridge's log; the link itself is up.
TEST(BridgeInProcessTest, ANegotiationRefusalIsInTheStatusWithTopicAndBothMd5s) {
  BoardThread board("imu");
  runtime::ComponentRegistry registry;
  components::RegisterAll(registry);
  const auto dds = testing::TestDds();
  runtime::Host host(BridgeOn(board), registry, dds);
  host.Start();
  runtime::Participant p(dds, {"bridge_in_process_test", ""});
  runtime::Reader<msg::BoardStatus> status(p, msg::topic::kBoardStatus, runtime::QosClass::kLatched);
  msg::BoardStatus st{};
  ASSERT_TRUE(WaitUntil([&] { return status.TakeLatest(st) && st.refused_topics > 0; }, 10s))
      << "refused_topics " << st.refused_topics;
  const std::string error = st.last_error;
  EXPECT_EQ(st.refused_topics, 1u);
  EXPECT_NE(error.find("topic 'imu' (spinal/Imu): md5 mismatch, expected "), std::string::npos) << error;
  EXPECT_NE(error.find("received 0123456789abcdef0123456789abcdef; topic refused"), std::string::npos) << error;
  EXPECT_TRUE(WaitUntil([&] { return status.TakeLatest(st) && st.link_up; }, 5s))
      << "the other topics negotiated: the link is up";
  host.RequestStop();
  host.Join();
}

}  // namespace
}  // namespace delta::sim
