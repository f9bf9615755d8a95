#pragma once
// The topic registry: every well-known topic, its type and its QoS class, defined once and
// shared by components, tools and tests.
#include <string_view>
#include <vector>

namespace delta::msg {

// QoS classes (see runtime/include/delta/runtime/qos.hpp for the policies of each).
enum class QosClass {
  kStream,     // periodic data: best-effort, keep-last-1 (staleness: the input's max_age)
  kCommand,    // setpoints/commands: best-effort, keep-last-1
  kRequest,    // discrete requests/responses: reliable, keep-last-32
  kLatched,    // state for late joiners: reliable, keep-last-1, transient-local
  kHeartbeat,  // component status: best-effort, keep-last-1 per key, liveliness AUTOMATIC
};

std::string_view QosClassName(QosClass c);

struct TopicInfo {
  std::string_view name;
  std::string_view type;  // full IDL type name, e.g. delta::msg::ImuSample
  QosClass qos;
};

namespace topic {
inline constexpr std::string_view kImu = "delta/imu";
inline constexpr std::string_view kMocapPose = "delta/mocap/pose";
inline constexpr std::string_view kServoStates = "delta/servo/states";
inline constexpr std::string_view kBattery = "delta/battery";
inline constexpr std::string_view kRobotState = "delta/robot_state";
inline constexpr std::string_view kEstimatorDiagnostics = "delta/estimator/diagnostics";
inline constexpr std::string_view kFlightCommand = "delta/flight/command";
inline constexpr std::string_view kGroundCommand = "delta/ground/command";
inline constexpr std::string_view kBoardCommand = "delta/spinal/command";
inline constexpr std::string_view kBoardStatus = "delta/spinal/status";
inline constexpr std::string_view kSetpoint = "delta/setpoint";
// Streamed trajectory from a user (mission script, planner) to the supervisor, which forwards it while hovering.
inline constexpr std::string_view kTrajectory = "delta/trajectory";
inline constexpr std::string_view kModeCommand = "delta/mode/command";
inline constexpr std::string_view kModeState = "delta/mode/state";
// The end effector's magnet (supervisor -> the magnet's driver; the twin in simulation).
inline constexpr std::string_view kMagnetCommand = "delta/magnet/command";
inline constexpr std::string_view kTeleop = "delta/teleop";
inline constexpr std::string_view kEndEffectorTarget = "delta/ee_target";
inline constexpr std::string_view kManipulationSetpoint = "delta/manipulation/setpoint";
inline constexpr std::string_view kIkStatus = "delta/ik/status";
inline constexpr std::string_view kFlightDiagnostics = "delta/flight/diagnostics";
inline constexpr std::string_view kGroundDiagnostics = "delta/ground/diagnostics";
inline constexpr std::string_view kComponentStatus = "delta/system/status";
inline constexpr std::string_view kExecutorStats = "delta/system/executor_stats";
inline constexpr std::string_view kSimClock = "delta/sim/clock";
inline constexpr std::string_view kSimTruth = "delta/sim/truth";
inline constexpr std::string_view kSimProps = "delta/sim/props";
inline constexpr std::string_view kLockstepAck = "delta/sim/ack";
inline constexpr std::string_view kParamRequest = "delta/param/request";
inline constexpr std::string_view kParamResponse = "delta/param/response";
inline constexpr std::string_view kDemoPose = "delta/demo/pose";
inline constexpr std::string_view kDemoEcho = "delta/demo/echo";
inline constexpr std::string_view kBenchPing = "delta/bench/ping";
inline constexpr std::string_view kBenchPong = "delta/bench/pong";
}  // namespace topic

// All registered topics, in a fixed order.
const std::vector<TopicInfo>& KnownTopics();

// nullptr when the topic is not registered.
const TopicInfo* FindTopic(std::string_view name);

}  // namespace delta::msg
