#include "delta/msg/topics.hpp"

namespace delta::msg {

std::string_view QosClassName(QosClass c) {
  switch (c) {
    case QosClass::kStream:
      return "stream";
    case QosClass::kCommand:
      return "command";
    case QosClass::kRequest:
      return "request";
    case QosClass::kLatched:
      return "latched";
    case QosClass::kHeartbeat:
      return "heartbeat";
  }
  return "?";
}

const std::vector<TopicInfo>& KnownTopics() {
  using Q = QosClass;
  static const std::vector<TopicInfo> kTopics = {
      {topic::kImu, "delta::msg::ImuSample", Q::kStream},
      {topic::kMocapPose, "delta::msg::MocapPose", Q::kStream},
      {topic::kServoStates, "delta::msg::ServoStates", Q::kStream},
      {topic::kBattery, "delta::msg::BatteryState", Q::kStream},
      {topic::kRobotState, "delta::msg::RobotState", Q::kStream},
      {topic::kEstimatorDiagnostics, "delta::msg::EstimatorDiagnostics", Q::kStream},
      {topic::kFlightCommand, "delta::msg::ActuatorCommand", Q::kStream},
      {topic::kGroundCommand, "delta::msg::ActuatorCommand", Q::kStream},
      {topic::kBoardCommand, "delta::msg::ActuatorCommand", Q::kCommand},
      {topic::kBoardStatus, "delta::msg::BoardStatus", Q::kLatched},
      {topic::kSetpoint, "delta::msg::PoseSetpoint", Q::kCommand},
      {topic::kTrajectory, "delta::msg::PoseSetpoint", Q::kStream},
      {topic::kModeCommand, "delta::msg::ModeCommand", Q::kRequest},
      {topic::kModeState, "delta::msg::ModeState", Q::kLatched},
      {topic::kMagnetCommand, "delta::msg::MagnetCommand", Q::kLatched},
      {topic::kTeleop, "delta::msg::TeleopCommand", Q::kCommand},
      {topic::kEndEffectorTarget, "delta::msg::EndEffectorTarget", Q::kRequest},
      {topic::kManipulationSetpoint, "delta::msg::ManipulationSetpoint", Q::kCommand},
      {topic::kIkStatus, "delta::msg::IkStatus", Q::kLatched},
      {topic::kFlightDiagnostics, "delta::msg::AllocatorDiagnostics", Q::kStream},
      {topic::kGroundDiagnostics, "delta::msg::AllocatorDiagnostics", Q::kStream},
      {topic::kComponentStatus, "delta::msg::ComponentStatus", Q::kHeartbeat},
      {topic::kExecutorStats, "delta::msg::ExecutorStats", Q::kStream},
      {topic::kSimClock, "delta::msg::SimClock", Q::kRequest},
      {topic::kSimTruth, "delta::msg::SimTruth", Q::kStream},
      {topic::kSimProps, "delta::msg::PropState", Q::kStream},
      {topic::kLockstepAck, "delta::msg::LockstepAck", Q::kRequest},
      {topic::kParamRequest, "delta::msg::ParamRequest", Q::kRequest},
      {topic::kParamResponse, "delta::msg::ParamResponse", Q::kRequest},
      {topic::kDemoPose, "delta::msg::MocapPose", Q::kStream},
      {topic::kDemoEcho, "delta::msg::MocapPose", Q::kStream},
      {topic::kBenchPing, "delta::msg::MocapPose", Q::kStream},
      {topic::kBenchPong, "delta::msg::MocapPose", Q::kStream},
  };
  return kTopics;
}

const TopicInfo* FindTopic(std::string_view name) {
  for (const auto& t : KnownTopics()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

}  // namespace delta::msg
