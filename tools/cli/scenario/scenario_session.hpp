#pragma once
// One run of the flight stack for a scenario: a private copy of bringup/sil_flight.yaml (own pty
// link) launched on the scenario's DDS domain and partition, and the user's side of it: mode
// requests answered through the latched mode state, a trajectory stream, the board status.
// The stack is stopped (SIGTERM, then waited for) when the session ends.
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "delta/runtime/topic.hpp"
#include "private_bringup.hpp"

namespace delta::tools {

class FlightRecorder;

struct SessionOptions {
  unsigned seed = 1;
  double duration_s = 120.0;          // the launcher stops the stack after this long regardless
  std::vector<std::string> env;       // extra environment for the stack (failure injection)
};

class ScenarioSession {
 public:
  ScenarioSession(const runtime::DdsConfig& dds, const SessionOptions& o);
  ~ScenarioSession();
  ScenarioSession(const ScenarioSession&) = delete;
  ScenarioSession& operator=(const ScenarioSession&) = delete;

  double Since() const;
  // A healthy estimator and a matched supervisor, then `settle_s` for the twin to come to rest on
  // the ground; false with the reason otherwise.
  bool WaitReady(double timeout_s, double settle_s, std::string* why);
  // Sends a request and waits for its answer; false with the refusal (or the timeout) in `error`.
  bool Request(delta_msg_ModeCommandKind k, const std::vector<double>& args = {}, std::string* error = nullptr);
  // Polls until the flight state is `want`, calling `each(t)` every 10 ms.
  bool WaitMode(delta_msg_FlightState want, double timeout_s, const std::function<void(double)>& each = {});
  // Calls `each(t)` every 10 ms for `seconds`; stops early when `each` returns false.
  void RunFor(double seconds, const std::function<bool(double)>& each);
  void StreamTrajectory(const msg::PoseSetpoint& s) { trajectory_.Write(s); }
  Eigen::Vector3d position();          // latest estimated CoG position
  std::vector<double> joints();         // latest estimated joint angles
  const msg::RobotState& robot_state() { Poll(); return robot_state_; }
  const msg::ModeState& mode() { Poll(); return mode_state_; }
  msg::BoardStatus board_status();
  runtime::Participant& participant() { return participant_; }
  unsigned seed() const { return seed_; }
  double wall_seconds() const { return Since(); }

 private:
  void Poll();
  unsigned seed_;
  runtime::Participant participant_;
  runtime::Writer<msg::ModeCommand> cmd_;
  runtime::Writer<msg::PoseSetpoint> trajectory_;
  runtime::Reader<msg::ModeState> mode_;
  runtime::Reader<msg::RobotState> state_;
  runtime::Reader<msg::BoardStatus> status_;
  PrivateBringup bringup_;
  pid_t stack_ = -1;
  std::chrono::steady_clock::time_point t0_;
  msg::ModeState mode_state_{};
  msg::RobotState robot_state_{};
  msg::BoardStatus board_status_{};
  uint32_t request_id_ = 0;
};

}  // namespace delta::tools
