#pragma once
// The flight state machine of the original navigator, as a pure function of (state, inputs, time):
// ARM_OFF -> START (board info sent) -> ARM_ON -> TAKEOFF -> HOVER -> LAND -> STOP -> ARM_OFF,
// FORCE_LANDING from any flying state on a failsafe. Every transition records its reason.
// ARM passes the pre-arm checks (pre_arm_checks.hpp) or is refused naming the one that failed.
// TAKEOFF climbs on a minimum-jerk profile from the measured position to the take-off height
// (peak speed takeoff_climb_speed_mps, with its feed-forward velocity and acceleration); the
// controller's integrators are held until the robot is airborne_height_m above the floor.
// In HOVER the reference moves by `goto` (straight line at goto_speed_mps, with the matching
// feed-forward velocity) or follows a streamed trajectory (`Track`, held when the stream stops).
// LAND descends at land_descend_vel_mps, the reference never more than land_lead_m below the
// robot (no run-away error on the floor); touchdown (touchdown_detector.hpp) -> STOP, where the
// thrust ramps to idle over stop_ramp_s with the integrators held, then ARM_OFF. A landing that
// has not touched down land_timeout_s after the descent should have ended stops where it is if
// the robot is at rest ("landing blocked"), else force-lands; either way it ends in ARM_OFF.
// FORCE_LANDING ends in ARM_OFF once the IMU reads rest for land_check_duration_s (after
// force_landing_to_halt_s): descending on the board's thrust ramp the IMU reads the thrust
// deficit, so rest means on the floor.
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "delta/control/stand_up_profile.hpp"
#include "delta/core/time.hpp"
#include "delta/msg/messages.hpp"
#include "delta/supervision/touchdown_detector.hpp"

namespace delta::supervision {

struct SupervisorParams {
  double takeoff_height_m = 0.8;
  double z_convergent_thresh_m = 0.05;
  double xy_convergent_thresh_m = 0.15;
  double hover_convergent_duration_s = 1.0;
  double land_descend_vel_mps = -0.3;
  double land_check_duration_s = 0.5;
  double land_vel_convergent_thresh_mps = 0.05;
  double arm_delay_s = 0.3;  // START: give the board its uav/motor info first
  double force_landing_to_halt_s = 1.0;
  double goto_speed_mps = 0.5;
  double track_timeout_s = 0.2;          // a trajectory stream this old is held (zero feed-forward)
  double teleop_timeout_s = 0.5;         // teleop with control silent this long -> LAND
  double takeoff_climb_speed_mps = 0.2;  // peak speed of the minimum-jerk climb
  double airborne_height_m = 0.02;       // integrators held below this height in TAKEOFF
  double land_lead_m = 0.15;             // the descending reference stays within this of the robot
  double stop_ramp_s = 1.0;              // thrust to idle after touchdown
  double land_timeout_s = 8.0;           // beyond the descent's expected duration
  TouchdownParams touchdown;
};

// Reference for the flight allocator, in world.
struct Setpoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0, yaw_acc = 0.0;  // feed-forward of a streamed turn
};

struct SupervisorInputs {
  bool estimator_healthy = false;
  std::string estimator_reason;
  bool allocator_alive = false;  // flight command fresh, not a safe value, not failing repeatedly
  std::string allocator_reason = "flight allocator command stale";  // why not alive
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero();
  double yaw = 0.0;  // of the CoG frame: takeoff keeps it
  // The IMU reads gravity and no rotation. Alone it cannot tell hovering from resting; during a
  // force landing the board's thrust floor is below the weight, so it means "on the ground".
  bool imu_at_rest = false;
  bool battery_low = false;    // below the low-voltage threshold for its duration
  double contact_z_m = NAN;    // lowest point of the contact arcs in world (NaN: unknown)
  double thrust_N = NAN;       // total thrust of the flight allocator's command
  std::string prearm_failure;  // first failed pre-arm check; empty when all pass
  // What the bridge says of the board. FORCE_LANDING (the board's own failsafe, or the bridge's
  // on a stale stream) is followed: in flight the supervisor force-lands too, on the ground it
  // stops the motors; a force-landing board ignores thrust commands, so anything else would be
  // the host disagreeing with the board.
  delta_msg_BoardArmState board_arm = delta_msg_BOARD_UNKNOWN;
};

enum class Request { kNone, kArm, kDisarm, kTakeoff, kLand, kForceLand, kHalt };

class FlightStateMachine {
 public:
  explicit FlightStateMachine(SupervisorParams p = {}) : p_(p), touchdown_(p.touchdown) {}
  // Advances at time t_s; returns false (and sets `error`) when `request` is refused in this state.
  bool Update(core::Time now, const SupervisorInputs& in, Request request, std::string* error);
  delta_msg_FlightState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  // Straight-line move of the hover reference to `goal` (yaw kept unless given); HOVER only.
  bool Goto(const Eigen::Vector3d& goal, std::optional<double> yaw, std::string* error);
  // One sample of a streamed trajectory at time t_s; HOVER only. Cancels a running goto.
  bool Track(core::Time now, const Setpoint& sample, std::string* error);
  // One teleop sample with the dead-man held: the reference moves at `v_W` and turns at
  // `yaw_rate`; HOVER only (elsewhere centred sticks return false without an error: nothing was
  // asked). Teleop then has control until Release or its timeout (-> LAND).
  bool Teleop(core::Time now, const Eigen::Vector3d& v_W, double yaw_rate, std::string* error);
  // The operator holds the dead-man while another component turns the sticks into motion (the
  // IK in MANIPULATION): the teleop-loss failsafe watches the stream, the target is untouched.
  void TeleopAlive(core::Time now);
  // The operator let go of the dead-man: the reference stops where it is.
  void ReleaseTeleop();
  bool teleop_active() const { return teleop_active_; }
  // What was implausible about the last Update's interval since the one before ("" if nothing):
  // the reference moved at most kMaxStepS then (core/interval.hpp).
  const std::string& interval_problem() const { return interval_problem_; }
  // A supervisor (re)started while the board is armed (its predecessor died): nobody holds the
  // robot. In the air force-land from ARM_OFF and disarm once at rest; standing or rolling on its
  // frames (`on_frames`: the link plane far from level, which no flight reaches) stop the motors
  // at once, as the ground failsafes do. False in any state but ARM_OFF.
  bool AdoptArmedBoard(core::Time now, delta_msg_BoardArmState board, bool on_frames);
  // Reference while flying (takeoff/hover/land), in world.
  const Setpoint& target() const { return target_; }
  bool motors_armed() const;
  // The controller must not integrate (on the floor before lift-off, after touchdown).
  bool hold_integrators() const;
  // Share of the flight allocator's thrust sent to the board: 1, ramping to 0 in STOP.
  double thrust_scale() const;
  // Height of the contact arcs (or of the CoG when they are unknown) above the take-off floor.
  double HeightAboveFloor(const SupervisorInputs& in) const;

 private:
  void ApplyFailsafes(double t, const SupervisorInputs& in, bool flying);
  // false (and `error`) when `req` is refused in this state.
  bool ApplyRequest(double t, const SupervisorInputs& in, Request req, bool flying, std::string* error);
  // The state's own progress: timers, references, landing and touchdown.
  void Advance(core::Time now, const SupervisorInputs& in);
  void Go(delta_msg_FlightState s, double t, std::string why);
  SupervisorParams p_;
  delta_msg_FlightState state_ = delta_msg_FS_ARM_OFF;
  std::string reason_ = "start-up";
  double entered_s_ = 0.0, converged_since_ = -1.0;
  Setpoint target_;
  std::optional<Eigen::Vector3d> goal_;
  double track_stamp_s_ = -1e9;
  bool teleop_active_ = false;
  static constexpr double kMaxStepS = 0.05;  // a pause does not become a jump of the reference
  bool updated_ = false;
  std::string interval_problem_;
  double teleop_stamp_s_ = -1e9, teleop_yaw_rate_ = 0.0;
  void MoveReference(double t, double dt);
  void StartTakeoff(double t, const SupervisorInputs& in);
  void StartLand(double t, const SupervisorInputs& in, const std::string& why);
  void UpdateTakeoff(double t, const SupervisorInputs& in);
  void UpdateLand(core::Time now, double dt, const SupervisorInputs& in);
  double last_update_s_ = 0.0;
  std::optional<control::StandUpProfile> climb_;  // z of the take-off reference over time
  double floor_contact_z_ = NAN, floor_cog_z_ = 0.0;
  bool airborne_ = false;
  double hover_thrust_N_ = NAN;  // what held the robot in the air when LAND began
  double land_deadline_s_ = 0.0;
  bool adopted_ = false;  // FORCE_LANDING adopted at start-up (AdoptArmedBoard)
  TouchdownDetector touchdown_;
};

}  // namespace delta::supervision
