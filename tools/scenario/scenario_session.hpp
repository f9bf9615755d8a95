#pragma once
// One run of the flight stack for a scenario: a private copy of the bringup (own pty link)
// launched on the scenario's DDS domain and partition, and the user's side of it: mode requests
// answered through the latched mode state, a trajectory stream, the board status. Real time
// (bringup/sil_flight.yaml) or lockstep (bringup/sim.yaml, the script a lockstep party: the same
// seed gives the same run). The stack is stopped (SIGTERM, then waited for) when the session ends.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <sys/types.h>

#include "private_bringup.hpp"
#include "scenario/session_backend.hpp"
#include "scenario/session_recording.hpp"

namespace delta::tools {

struct SessionOptions {
  unsigned seed = 1;
  double duration_s = 120.0;     // the launcher stops the stack after this long regardless (wall)
  std::vector<std::string> env;  // extra environment for the stack (failure injection)
  bool lockstep = false;
  bool container = false;  // lockstep: all components in one process (sim_container.yaml)
  std::string bringup;     // real time: this file instead of bringup/sil_flight.yaml
  bool ground = false;     // lockstep with the ground allocator (bringup/sim_ground.yaml)
  std::vector<std::pair<std::string, std::string>> replacements;  // further edits of the private bringup copy
  std::string lockstep_bringup;  // lockstep: this file instead of sim.yaml or its variants
  std::string record_file;       // non-empty: the run's topics into this MCAP file
};

class ScenarioSession {
 public:
  ScenarioSession(const runtime::DdsConfig& dds, const SessionOptions& o);
  ~ScenarioSession();
  ScenarioSession(const ScenarioSession&) = delete;
  ScenarioSession& operator=(const ScenarioSession&) = delete;

  // Mission clock: wall seconds since the launch, or simulated seconds in lockstep.
  double Since();
  // A healthy estimator and a matched supervisor, then `settle_s` for the twin to come to rest on
  // the ground; false with the reason otherwise.
  bool WaitReady(double timeout_s, double settle_s, std::string* why);
  // Sends a request without waiting (mode().last_request_id answers it); its id.
  uint32_t SendRequest(delta_msg_ModeCommandKind k, const std::vector<double>& args = {},
                       const std::string& source = "scenario");
  // Sends a request and waits for its answer; false with the refusal (or the timeout) in `error`.
  bool Request(delta_msg_ModeCommandKind k, const std::vector<double>& args = {}, std::string* error = nullptr);
  // Polls until the flight state is `want`, calling `each(t)` every 10 ms.
  bool WaitMode(delta_msg_FlightState want, double timeout_s, const std::function<void(double)>& each = {});
  // Waits until the bridge reports the board's ARM_OFF acknowledged (arm state known, not armed);
  // false with what the status said otherwise. The host saying disarmed is not enough.
  bool WaitBoardDisarmed(double timeout_s, std::string* why, const std::function<void(double)>& each = {});
  // Calls `each(t)` every 10 ms for `seconds`; stops early when `each` returns false.
  void RunFor(double seconds, const std::function<bool(double)>& each);
  void StreamTrajectory(const msg::PoseSetpoint& s) { backend_->Send(s); }
  void SendEeTarget(const msg::EndEffectorTarget& t) { backend_->Send(t); }
  void SendTeleop(const msg::TeleopCommand& t) { backend_->Send(t); }
  // The twin's props (scenes with props): the latest state, and every sample since the last call.
  const msg::PropState& props() {
    Poll();
    return inbox_.props;
  }
  std::vector<msg::PropState> TakePropSamples() {
    Poll();
    return std::exchange(inbox_.prop_samples, {});
  }
  const msg::IkStatus& ik_status() {
    Poll();
    return inbox_.ik;
  }
  std::vector<double> joints();  // latest estimated joint angles
  const msg::RobotState& robot_state() {
    Poll();
    return inbox_.state;
  }
  const msg::ModeState& mode() {
    Poll();
    return inbox_.mode;
  }
  const msg::BoardStatus& board_status() {
    Poll();
    return inbox_.status;
  }
  // Streams since the last call (for the recorder); each sample is handed out once.
  Inbox TakeStreams();
  unsigned seed() const { return seed_; }
  // Pid of the stack's process NAME (a child of the launcher: `delta_host ... --process NAME`, or
  // the simulator for "sim"); -1 when it is not running (fault drills).
  pid_t StackProcess(const std::string& name) const;
  // Signals the launcher itself (the safe-stop scenario); StackExit: its exit code once it has
  // exited (reaped here), std::nullopt while it runs.
  void SignalStack(int sig) const;
  std::optional<int> StackExit();
  bool lockstep() const { return backend_->simulated_time(); }
  double wall_seconds() const;
  // Wall seconds of the mission itself (without the stack's start-up).
  double mission_wall_seconds() { return backend_->WallSinceFirstTick(); }

 private:
  void Poll();
  unsigned seed_;
  std::unique_ptr<SessionBackend> backend_;
  std::unique_ptr<PrivateBringup> bringup_;
  std::unique_ptr<SessionRecording> recording_;
  pid_t stack_ = -1;
  std::optional<int> stack_exit_;
  std::chrono::steady_clock::time_point wall0_;
  Inbox inbox_;
  uint32_t request_id_ = 0;
};

}  // namespace delta::tools
