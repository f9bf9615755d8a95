#include "delta/components/register_all.hpp"

#include "delta/estimator/estimator_component.hpp"
#include "delta/flight_allocator/flight_allocator_component.hpp"
#include "delta/ground_allocator/ground_allocator_component.hpp"
#include "delta/ik_teleop/ik_teleop_component.hpp"
#include "delta/mode_supervisor/mode_supervisor_component.hpp"
#include "delta/spinal_bridge/spinal_bridge_component.hpp"
#include "demo/bench_ping_pong.hpp"
#include "demo/pose_echo.hpp"
#include "demo/pose_source.hpp"

namespace delta::components {

void RegisterAll(runtime::ComponentRegistry& r) {
  r.Register<demo::PoseSource>("demo_pose_source", "publishes a pose moving on a circle (demo, tests)");
  r.Register<demo::PoseEcho>("demo_pose_echo", "republishes each received pose (demo, tests)");
  r.Register<demo::BenchPing>("bench_ping", "latency benchmark: sends pings, measures round trips");
  r.Register<demo::BenchPong>("bench_pong", "latency benchmark: answers pings");
  r.Register<estimator::EstimatorComponent>("estimator",
                                            "IMU + motion capture fusion with latency compensation; robot state");
  r.Register<flight_allocator::FlightAllocatorComponent>(
      "flight_allocator", "position/attitude PID and nonlinear thrust/vectoring allocation");
  r.Register<ground_allocator::GroundAllocatorComponent>(
      "ground_allocator",
      "attitude control on the contact frames and ground allocation (friction pyramid, no lift-off)");
  r.Register<ik_teleop::IkTeleopComponent>(
      "ik_teleop", "whole-body IK with the rolling contact: end-effector targets and sticks -> manipulation setpoints");
  r.Register<mode_supervisor::ModeSupervisorComponent>(
      "mode_supervisor", "flight state machine, the only writer of the board command, failsafes");
  r.Register<spinal_bridge::SpinalBridgeComponent>("spinal_bridge",
                                                   "the Spinal flight controller over its serial link <-> DDS");
}

}  // namespace delta::components
