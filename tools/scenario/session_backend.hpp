#pragma once
// How a scenario script meets the running stack. Two backends: real time (DDS readers polled by
// the script every 10 ms of wall time) and lockstep (the script is a party of the simulator's
// lockstep, advancing one 10 ms tick of simulated time per wait, so that a run is reproducible).
#include <vector>

#include "delta/runtime/topic.hpp"

namespace delta::tools {

// What arrived since the script last looked: the latest of each state topic, and every sample of
// the streams the recorder needs (the recorder takes them out).
struct Inbox {
  msg::ModeState mode{};
  msg::RobotState state{};
  msg::BoardStatus status{};
  msg::IkStatus ik{};
  msg::PropState props{};  // the twin's props (scenes with props only)
  std::vector<msg::RobotState> states;
  std::vector<msg::PropState> prop_samples;
  std::vector<msg::ActuatorCommand> board, flight;
  std::vector<msg::AllocatorDiagnostics> diagnostics;  // flight and ground allocators
  size_t mocap_samples = 0;
  // Appends `more`'s streams and takes its latest values.
  void Append(const Inbox& more) {
    mode = more.mode;
    status = more.status;
    ik = more.ik;
    if (!more.prop_samples.empty()) props = more.props;
    prop_samples.insert(prop_samples.end(), more.prop_samples.begin(), more.prop_samples.end());
    state = more.state;
    states.insert(states.end(), more.states.begin(), more.states.end());
    board.insert(board.end(), more.board.begin(), more.board.end());
    flight.insert(flight.end(), more.flight.begin(), more.flight.end());
    diagnostics.insert(diagnostics.end(), more.diagnostics.begin(), more.diagnostics.end());
    mocap_samples += more.mocap_samples;
  }
  void ClearStreams() {
    states.clear();
    prop_samples.clear();
    board.clear();
    flight.clear();
    diagnostics.clear();
    mocap_samples = 0;
  }
};

class SessionBackend {
 public:
  virtual ~SessionBackend() = default;
  virtual double Now() = 0;             // mission clock, s (wall or simulated)
  virtual void Wait() = 0;              // until the next 10 ms tick
  virtual void Collect(Inbox& in) = 0;  // appends what arrived, updates the latest values
  virtual void Send(const msg::ModeCommand& c) = 0;
  virtual void Send(const msg::PoseSetpoint& s) = 0;
  virtual void Send(const msg::EndEffectorTarget& t) = 0;
  virtual void Send(const msg::TeleopCommand& t) = 0;
  virtual bool SupervisorMatched() = 0;
  virtual bool simulated_time() const = 0;
  // Wall seconds since the first tick of the mission clock (the stack's start-up excluded).
  virtual double WallSinceFirstTick() = 0;
};

}  // namespace delta::tools
