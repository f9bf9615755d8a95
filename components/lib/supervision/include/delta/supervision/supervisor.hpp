#pragma once
// The supervisor's core: the one place that decides the board command. It runs the flight state
// machine on requests, the ground mode machine on the ground, blends the hand-over between the
// allocators and applies the failsafes (see the mode supervisor component's header for the
// rules). Pure: time comes with each frame, nothing is read from a clock, DDS or the runtime.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "delta/allocation/flight_allocation.hpp"
#include "delta/model/robot_description.hpp"
#include "delta/supervision/command_blend.hpp"
#include "delta/supervision/flight_state_machine.hpp"
#include "delta/supervision/grasp_monitor.hpp"
#include "delta/supervision/ground_mode_machine.hpp"
#include "delta/supervision/magnet_switch.hpp"
#include "delta/supervision/pre_arm_checks.hpp"
#include "delta/supervision/supervisor_io.hpp"

namespace delta::supervision {

struct SupervisorConfig {
  SupervisorParams flight;
  GroundParams ground;
  double handover_s = 0.3;  // thrust blend between allocators
  double low_voltage_V = 21.0, low_duration_s = 2.0;
  double teleop_speed_mps = 0.5, teleop_yaw_rate_radps = 0.5;
  // Standing or rolling, the dead-man held: the forward stick rolls, the yaw stick steers.
  double teleop_roll_pitch_rate_radps = 0.5, teleop_roll_yaw_rate_radps = 0.3;
  // Manipulation in flight: the CoG target may move at most this fast between IK setpoints.
  double manipulation_max_speed_mps = 0.5;
  GraspParams grasp;
  double grasp_squeeze_m = 0.02;  // a grasp by width closes the end links this much narrower
  // Friction between the end links and the object in the payload pre-check (sponge on the faces:
  // about 1, the reference's S1; the robot description's mu is the floor's).
  double grasp_friction_mu = 1.0;
  double grasp_grip_margin = 2.0;  // the squeeze must carry the object's weight this many times over
};

class Supervisor {
 public:
  Supervisor(SupervisorConfig config, model::RobotDescription description);
  SupervisorOutput Step(const SupervisorFrame& frame);

  delta_msg_FlightState flight_state() const { return sm_.state(); }
  delta_msg_GroundMode ground_mode() const { return gm_.mode(); }

 private:
  // Per tick; valid during Step only.
  struct Tick {
    const SupervisorFrame& f;
    SupervisorInputs in;
    SupervisorOutput& out;
    void Log(LogLine::Level level, std::string text) const { out.log.push_back({level, std::move(text)}); }
  };
  SupervisorInputs ReadInputs(const SupervisorFrame& f);
  PreArmInputs PreArm(const SupervisorFrame& f, const SupervisorInputs& in) const;
  bool BoardKnownAtStartUp(const Tick& k);
  bool HandleRequests(const Tick& k);
  bool HandleRequest(const Tick& k, const SupervisorInputs& in, const msg::ModeCommand& r, std::string* error);
  bool HandleGroundRequest(const Tick& k, const SupervisorInputs& in, const msg::ModeCommand& r, std::string* error);
  bool SetJointTargets(const msg::ModeCommand& r, std::string* error);
  // Where the joints may be commanded freely: hovering, or armed or not on the ground.
  bool JointsMayMove() const;
  // `q` (count values) within the joint limits into `out`; "" or why not, starting with `what`.
  std::string CheckJointTargets(const double* q, int count, const std::string& what, std::vector<double>& out) const;
  // supervisor_manipulation.cpp: the motion flag and the whole-body IK's setpoints.
  bool SetMotionMode(const Tick& k, const msg::ModeCommand& r, std::string* error);
  void FollowManipulation(const Tick& k);
  std::string AcceptManipulation(const Tick& k, const msg::ManipulationSetpoint& m);
  // supervisor_grasp.cpp: CMD_GRASP / CMD_RELEASE and the grasp's watch.
  // The joints a grasp closes to and those that hold the object (by width: at its width, where
  // the links stop on it; by joints the object is not known: the angles asked for).
  struct GraspShapes {
    Eigen::VectorXd close, hold;
  };
  std::optional<GraspShapes> GraspJoints(const msg::ModeCommand& r, double* mass_kg, std::string* error) const;
  bool Grasp(const Tick& k, const msg::ModeCommand& r, std::string* error);
  bool ReleaseGrasp(const Tick& k, std::string* error);
  void SuperviseGrasp(const Tick& k);
  // supervisor_magnet.cpp: CMD_MAGNET.
  bool SwitchMagnet(const Tick& k, const msg::ModeCommand& r, std::string* error);
  void FollowTrajectory(const Tick& k);
  void HandleTeleop(const Tick& k);
  void TeleopRoll(const Tick& k, double forward, double yaw, std::string* error);
  void StopTeleopRoll(const Tick& k, LogLine::Level level, const std::string& why);
  void SuperviseGround(const Tick& k);
  // Why the ground allocator's latest command cannot drive the board ("" when it can): stale, or
  // its safe value. The ground failsafe and the stand request share it.
  static std::string GroundCommandProblem(const SupervisorFrame& f);
  std::optional<msg::ActuatorCommand> BoardCommand(const Tick& k);
  std::optional<msg::PoseSetpoint> Setpoint(const Tick& k);
  msg::ModeState ModeState(const Tick& k) const;
  Eigen::Matrix3d MeasuredAttitude(const SupervisorFrame& f) const;
  bool flying() const;

  const SupervisorConfig config_;
  const model::RobotDescription desc_;
  FlightStateMachine sm_;
  GroundModeMachine gm_;
  CommandBlend blend_;
  std::vector<double> joint_targets_;  // empty: joints stay where they are
  GraspMonitor grasp_;
  MagnetSwitch magnet_;
  std::unique_ptr<allocation::FlightAllocator> payload_alloc_;  // the grasp's payload pre-check
  double low_since_s_ = -1.0;
  // Consecutive allocator results from a fallback stage; 10 (0.1 s at 100 Hz) force-land.
  static constexpr int kMaxFailedAllocations = 10;
  static constexpr double kJointLimitTolerance_rad = 1e-4;
  static constexpr double kNearlyLyingRad = 0.35;  // DOWN: the frames are about to take the robot
  static constexpr double kOnFramesTiltRad = 0.8;
  // Start-up: no board command until the board's state is known (bridge status) or this long.
  static constexpr int64_t kStartUpWaitNs = 1'000'000'000;
  int failed_allocations_ = 0, failed_ground_allocations_ = 0;
  std::string trajectory_error_, teleop_error_;
  std::string manipulation_status_ = "not manipulating (locomotion)";
  double manipulation_at_s_ = 0.0;
  bool teleop_rolling_ = false;  // the sticks, not a roll request, set the rolling rates
  double teleop_roll_stamp_s_ = 0.0;
  bool ground_failsafe_ = false;
  std::string ground_failsafe_reason_;
  delta_msg_MotionMode motion_mode_ = delta_msg_MM_LOCOMOTION;
  bool board_adopted_ = false, ticked_ = false;
  int64_t first_tick_ns_ = 0;
  uint32_t last_request_id_ = 0;
  bool last_accepted_ = true;
  std::string last_error_;
};

}  // namespace delta::supervision
