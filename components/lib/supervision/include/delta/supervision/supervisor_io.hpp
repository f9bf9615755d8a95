#pragma once
// What the supervisor core reads in one tick and what it decides, as plain data: the adapter
// fills a SupervisorFrame from its ports and publishes a SupervisorOutput; a test builds frames
// by hand on a clock of its own.
#include <optional>
#include <string>
#include <vector>

#include "delta/core/time.hpp"
#include "delta/msg/messages.hpp"

namespace delta::supervision {

// The latest sample of one input as the tick sees it.
template <class T>
struct Latest {
  std::optional<T> value;  // the last sample received, however old
  bool fresh = false;      // received and within the input's maximum age
  bool updated = false;    // new since the previous tick
};

struct SupervisorFrame {
  core::Time now;  // the tick's time (monotonic, simulated in lockstep)
  Latest<msg::RobotState> state;
  Latest<msg::ImuSample> imu;
  Latest<msg::ActuatorCommand> flight, ground;
  Latest<msg::PoseSetpoint> trajectory;
  Latest<msg::BatteryState> battery;
  Latest<msg::TeleopCommand> teleop;
  Latest<msg::ManipulationSetpoint> manipulation;
  Latest<msg::BoardStatus> board_status;
  Latest<msg::ServoStates> servos;         // the joint servos' loads: the grasp's watch
  std::vector<msg::ModeCommand> requests;  // received since the previous tick, in order
};

struct LogLine {
  enum class Level { kInfo, kWarn } level = Level::kInfo;
  std::string text;
};

struct SupervisorOutput {
  std::optional<msg::ActuatorCommand> board;  // none: nothing goes to the board this tick
  std::optional<msg::PoseSetpoint> setpoint;
  std::optional<msg::MagnetCommand> magnet;  // at the start and on every change
  msg::ModeState mode{};
  std::string status;        // one line for the component's heartbeat
  std::vector<LogLine> log;  // transitions, refusals and failsafes of this tick
};

}  // namespace delta::supervision
