// delta_sim (MuJoCo + emulated Spinal board) and the Spinal bridge in separate processes: sensor
// data of the simulated robot reach DDS, and actuator commands on DDS move the robot.
#include <array>
#include <csignal>
#include <map>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "delta/allocation/flight_allocation.hpp"
#include "delta/runtime/topic.hpp"
#include "host_fixture.hpp"
#include "robot_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

TEST(SilTwinTest, SimulatedSensorsReachDdsAndCommandsLiftTheRobot) {
  const std::string link = TempPath("sim_pty");
  ChildProcess sim({BinDir() + "/delta_sim", "--link", link, "--speed", "1", "--seconds", "30", "--domain",
                    std::to_string(TestDomainId()), "--partition", TestDds().partition},
                   TempPath("sim.log"));
  ASSERT_TRUE(WaitFor([&] { return access(link.c_str(), F_OK) == 0; }, 10s)) << sim.Log();
  auto bridge = SpawnHost({"--component", "spinal_bridge:bridge", "-p", "bridge.device:=" + link}, "sil_bridge");
  runtime::Participant p(TestDds(), {"test", ""});
  runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, runtime::QosClass::kStream);
  runtime::Reader<msg::MocapPose> mocap(p, msg::topic::kMocapPose, runtime::QosClass::kStream, {64});
  runtime::Writer<msg::ActuatorCommand> cmd(p, msg::topic::kBoardCommand, runtime::QosClass::kCommand);
  msg::ImuSample s{};
  ASSERT_TRUE(WaitFor([&] { return imu.TakeLatest(s); }, 10s)) << bridge->Log();
  std::this_thread::sleep_for(1s);  // let it settle on the ground
  ASSERT_TRUE(imu.TakeLatest(s));
  EXPECT_NEAR(Eigen::Vector3d(s.acc_mps2[0], s.acc_mps2[1], s.acc_mps2[2]).norm(), 9.81, 0.5)
      << "at rest the IMU reads gravity";
  std::vector<runtime::Received<msg::MocapPose>> poses;
  mocap.Take(poses, 64);
  ASSERT_FALSE(poses.empty()) << "mocap on DDS";
  const double z0 = poses.back().value.p_WB_m[2];
  // Arm and command, open loop, the allocation of a pure upward force of 1.3 m g at the CoG
  // (equal thrusts would flip the robot: its CoG is off the rotors' centroid).
  const auto& desc = ::delta::testing::DeltaRobot();
  model::Kinematics k(desc);
  ComputeKinematics(desc, k, desc.standard_joint_angles_rad, Eigen::VectorXd::Zero(3));
  allocation::Wrench w;
  w << 0, 0, 1.3 * k.mass_kg * desc.gravity_mps2, 0, 0, 0;
  allocation::FlightAllocator allocator(3);
  const auto a = allocator.Solve(model::MakeRotorGeometry(desc, k), w);
  ASSERT_TRUE(a.ok) << a.reason;
  msg::ActuatorCommand c{};
  c.armed = true;
  c.rotor_count = 3;
  for (int i = 0; i < 3; ++i) {
    c.thrust_N[i] = a.lambda[i];
    c.vectoring_rad[i] = a.phi[i];
  }
  for (int k = 0; k < 75; ++k) {
    cmd.Write(c);
    std::this_thread::sleep_for(20ms);
  }
  poses.clear();
  mocap.Take(poses, 64);
  ASSERT_FALSE(poses.empty());
  EXPECT_GT(poses.back().value.p_WB_m[2], z0 + 0.3) << "the commanded thrust lifted the simulated robot"
                                                    << "\n"
                                                    << sim.Log();
}

}  // namespace
}  // namespace delta::testing

namespace delta::testing {
namespace {

struct ImuTrace {
  std::map<int64_t, std::array<double, 6>> by_stamp;  // sample time -> acc, gyro
  std::string sim_log;
};

// delta_sim in lockstep with the bridge in simulated time, 3 s of simulated time as fast as possible.
ImuTrace RunLockstepTwin(const std::string& tag, unsigned seed) {
  const std::string link = TempPath(tag + "_pty");
  runtime::Participant p(TestDds(), {"observer", ""});
  runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, runtime::QosClass::kStream, {2048});
  ChildProcess sim(
      {BinDir() + "/delta_sim", "--link", link, "--lockstep", "1", "--speed", "0", "--seconds", "3", "--seed",
       std::to_string(seed), "--domain", std::to_string(TestDomainId()), "--partition", TestDds().partition},
      TempPath(tag + "_sim.log"));
  EXPECT_TRUE(WaitFor([&] { return access(link.c_str(), F_OK) == 0; }, 10s));
  auto bridge = SpawnHost({"--sim-time", "--component", "spinal_bridge:bridge", "-p", "bridge.device:=" + link, "-p",
                           "bridge.lockstep:=true"},
                          tag + "_bridge");
  EXPECT_TRUE(sim.Wait(60s).has_value()) << sim.Log();
  std::this_thread::sleep_for(200ms);
  std::vector<runtime::Received<msg::ImuSample>> got;
  imu.Take(got, 4096);
  ImuTrace t;
  for (const auto& r : got) {
    const auto& s = r.value;
    t.by_stamp[s.header.stamp_ns] = {s.acc_mps2[0],   s.acc_mps2[1],   s.acc_mps2[2],
                                     s.gyro_radps[0], s.gyro_radps[1], s.gyro_radps[2]};
  }
  t.sim_log = sim.Log();
  return t;
}

TEST(SilTwinTest, LockstepRunsThroughTheSerialBridgeAreReproducible) {
  const ImuTrace a = RunLockstepTwin("ls_a", 5), b = RunLockstepTwin("ls_b", 5);
  ASSERT_GT(a.by_stamp.size(), 300u) << a.sim_log;
  size_t compared = 0;
  for (const auto& [stamp, v] : a.by_stamp) {
    if (stamp < 500'000'000) continue;  // the observer may join late
    auto it = b.by_stamp.find(stamp);
    ASSERT_NE(it, b.by_stamp.end()) << "sample at " << stamp << " ns only in run a";
    EXPECT_EQ(v, it->second) << stamp;
    ++compared;
  }
  EXPECT_GE(compared, 400u);
  EXPECT_NE(a.sim_log.find("real_time_factor="), std::string::npos);
}

}  // namespace
}  // namespace delta::testing

namespace delta::testing {
namespace {

TEST(SilTwinTest, BringupFileBringsSensorAndBoardDataOntoDds) {
  runtime::Participant p(TestDds(), {"observer", ""});
  runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, runtime::QosClass::kStream, {256});
  runtime::Reader<msg::ServoStates> servos(p, msg::topic::kServoStates, runtime::QosClass::kStream);
  runtime::Reader<msg::BatteryState> battery(p, msg::topic::kBattery, runtime::QosClass::kStream);
  runtime::Reader<msg::BoardStatus> status(p, msg::topic::kBoardStatus, runtime::QosClass::kLatched);
  runtime::Reader<msg::MocapPose> mocap(p, msg::topic::kMocapPose, runtime::QosClass::kStream);
  std::vector<std::string> argv = {BinDir() + "/delta",
                                   "launch",
                                   SourceDir() + "/bringup/sil.yaml",
                                   "--all-local",
                                   "--duration",
                                   "60",
                                   "--domain",
                                   std::to_string(TestDomainId()),
                                   "--partition",
                                   TestDds().partition};
  ChildProcess launch(argv, TempPath("sil_launch.log"));
  msg::ServoStates sv{};
  msg::BatteryState bat{};
  msg::BoardStatus st{};
  msg::MocapPose mp{};
  ASSERT_TRUE(WaitFor([&] { return servos.TakeLatest(sv); }, 15s)) << launch.Log();
  EXPECT_TRUE(WaitFor([&] { return battery.TakeLatest(bat); }, 3s));
  EXPECT_TRUE(WaitFor([&] { return mocap.TakeLatest(mp); }, 3s));
  // The first window may open before the link does and hold only part of a second's bytes.
  EXPECT_TRUE(WaitFor([&] { return status.TakeLatest(st) && st.link_up && st.rx_Bps > 5000.0; }, 5s))
      << "link utilisation reported: rx " << st.rx_Bps << " B/s";
  EXPECT_EQ(sv.count, 5) << "3 gimbals and 2 joints";
  double joint = 0;
  for (int i = 0; i < sv.count; ++i) {
    if (sv.servos[i].kind == delta_msg_SERVO_JOINT) joint = sv.servos[i].angle_rad;
  }
  EXPECT_NEAR(joint, 2.094, 0.05) << "the standard shape, read through the servo counts";
  EXPECT_NEAR(bat.voltage_V, 25.2, 0.3);
  std::vector<runtime::Received<msg::ImuSample>> got;
  imu.Take(got, 256);
  EXPECT_FALSE(got.empty());
  // --duration is only a cap: under ASan the twin and the bridge take more than the 6 s it was
  // to bring the first servo states (CI of a clean clone); the launcher stops on SIGTERM.
  launch.Signal(SIGTERM);
  EXPECT_TRUE(launch.Wait(20s).has_value());
}

}  // namespace
}  // namespace delta::testing
