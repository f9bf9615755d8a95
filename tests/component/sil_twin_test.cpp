// delta_sim (MuJoCo + emulated Spinal board) and the Spinal bridge in separate processes: sensor
// data of the simulated robot reach DDS, and actuator commands on DDS move the robot.
#include <gtest/gtest.h>

#include "delta/allocation/flight_allocation.hpp"
#include "delta/runtime/topic.hpp"
#include <Eigen/Core>

#include "host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

TEST(SilTwinTest, SimulatedSensorsReachDdsAndCommandsLiftTheRobot) {
  const std::string link = TempPath("sim_pty");
  ChildProcess sim({BinDir() + "/delta_sim", "--link", link, "--speed", "1", "--seconds", "30", "--domain", std::to_string(TestDomainId()),
                    "--partition", TestDds().partition},
                   TempPath("sim.log"));
  ASSERT_TRUE(WaitFor([&] { return access(link.c_str(), F_OK) == 0; }, 10s)) << sim.Log();
  auto bridge = SpawnHost({"--component", "spinal_bridge:bridge", "-p", "bridge.device:=" + link}, "sil_bridge");
  runtime::Participant p(TestDds(), {"test", ""});
  runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, runtime::QosClass::kStream);
  runtime::Reader<msg::MocapPose> mocap(p, msg::topic::kMocapPose, runtime::QosClass::kStream, {std::nullopt, 64});
  runtime::Writer<msg::ActuatorCommand> cmd(p, msg::topic::kBoardCommand, runtime::QosClass::kCommand);
  msg::ImuSample s{};
  ASSERT_TRUE(WaitFor([&] { return imu.TakeLatest(s); }, 10s)) << bridge->Log();
  std::this_thread::sleep_for(1s);  // let it settle on the ground
  ASSERT_TRUE(imu.TakeLatest(s));
  EXPECT_NEAR(Eigen::Vector3d(s.acc_mps2[0], s.acc_mps2[1], s.acc_mps2[2]).norm(), 9.81, 0.5) << "at rest the IMU reads gravity";
  std::vector<runtime::Received<msg::MocapPose>> poses;
  mocap.Take(poses, 64);
  ASSERT_FALSE(poses.empty()) << "mocap on DDS";
  const double z0 = poses.back().value.p_WB_m[2];
  // Arm and command, open loop, the allocation of a pure upward force of 1.3 m g at the CoG
  // (equal thrusts would flip the robot: its CoG is off the rotors' centroid).
  const auto desc = model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml");
  model::Kinematics k(desc);
  ComputeKinematics(desc, k, desc.standard_joint_angles_rad, Eigen::VectorXd::Zero(3));
  alloc::Wrench w;
  w << 0, 0, 1.3 * k.mass_kg * desc.gravity_mps2, 0, 0, 0;
  alloc::FlightAllocator allocator(3);
  const auto a = allocator.Solve(alloc::MakeRotorGeometry(desc, k), w);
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
  EXPECT_GT(poses.back().value.p_WB_m[2], z0 + 0.3) << "the commanded thrust lifted the simulated robot" << "\n" << sim.Log();
}

}  // namespace
}  // namespace delta::testing
