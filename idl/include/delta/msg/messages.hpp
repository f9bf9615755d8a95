#pragma once
// Single include for the DELTA message types (idlc-generated C structs) and their reflection.
#include "delta/msg/reflect.hpp"
#include "delta/msg/topics.hpp"

namespace delta::msg {
using Header = delta_msg_Header;
using ImuSample = delta_msg_ImuSample;
using MocapPose = delta_msg_MocapPose;
using ServoState = delta_msg_ServoState;
using ServoStates = delta_msg_ServoStates;
using BatteryState = delta_msg_BatteryState;
using BoardStatus = delta_msg_BoardStatus;
using RobotState = delta_msg_RobotState;
using EstimatorDiagnostics = delta_msg_EstimatorDiagnostics;
using ActuatorCommand = delta_msg_ActuatorCommand;
using PoseSetpoint = delta_msg_PoseSetpoint;
using ModeCommand = delta_msg_ModeCommand;
using MagnetCommand = delta_msg_MagnetCommand;
using ModeState = delta_msg_ModeState;
using TeleopCommand = delta_msg_TeleopCommand;
using EndEffectorTarget = delta_msg_EndEffectorTarget;
using ManipulationSetpoint = delta_msg_ManipulationSetpoint;
using IkStatus = delta_msg_IkStatus;
using AllocatorDiagnostics = delta_msg_AllocatorDiagnostics;
using ComponentStatus = delta_msg_ComponentStatus;
using ExecutorStats = delta_msg_ExecutorStats;
using SimTruth = delta_msg_SimTruth;
using PropSample = delta_msg_PropSample;
using PropState = delta_msg_PropState;
using SimClock = delta_msg_SimClock;
using LockstepAck = delta_msg_LockstepAck;
using ParamRequest = delta_msg_ParamRequest;
using ParamResponse = delta_msg_ParamResponse;
}  // namespace delta::msg
