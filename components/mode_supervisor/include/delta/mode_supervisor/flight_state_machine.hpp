#pragma once
// The flight state machine of the original navigator, as a pure function of (state, inputs, time):
// ARM_OFF -> START (board info sent) -> ARM_ON -> TAKEOFF -> HOVER -> LAND -> STOP -> ARM_OFF,
// FORCE_LANDING from any flying state on a failsafe. Every transition records its reason.
// In HOVER the reference moves by `goto` (straight line at goto_speed_mps, with the matching
// feed-forward velocity) or follows a streamed trajectory (`Track`, held when the stream stops).
#include <optional>
#include <string>

#include <Eigen/Core>

#include "delta/msg/messages.hpp"

namespace delta::supervisor {

struct SupervisorParams {
  double takeoff_height_m = 0.8;
  double z_convergent_thresh_m = 0.05;
  double xy_convergent_thresh_m = 0.15;
  double hover_convergent_duration_s = 1.0;
  double land_descend_vel_mps = -0.3;
  double land_check_duration_s = 0.5;
  double land_vel_convergent_thresh_mps = 0.05;
  double arm_delay_s = 0.3;            // START: give the board its uav/motor info first
  double force_landing_to_halt_s = 1.0;
  double goto_speed_mps = 0.5;
  double track_timeout_s = 0.2;        // a trajectory stream this old is held (zero feed-forward)
  double teleop_timeout_s = 0.5;       // teleop with control silent this long -> LAND
};

// Reference for the flight allocator, in world.
struct Setpoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

struct SupervisorInputs {
  bool estimator_healthy = false;
  std::string estimator_reason;
  bool allocator_alive = false;        // flight command fresh, not a safe value, not failing repeatedly
  std::string allocator_reason = "flight allocator command stale";  // why not alive
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero();
  double yaw = 0.0;                    // of the CoG frame: takeoff keeps it
  // The IMU reads gravity and no rotation. Alone it cannot tell hovering from resting; during a
  // force landing the board's thrust floor is below the weight, so it means "on the ground".
  bool imu_at_rest = false;
  bool battery_low = false;            // below the low-voltage threshold for its duration
};

enum class Request { kNone, kArm, kDisarm, kTakeoff, kLand, kForceLand, kHalt };

class FlightStateMachine {
 public:
  explicit FlightStateMachine(SupervisorParams p = {}) : p_(p) {}
  // Advances at time t_s; returns false (and sets `error`) when `request` is refused in this state.
  bool Update(double t_s, const SupervisorInputs& in, Request request, std::string* error);
  delta_msg_FlightState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  // Straight-line move of the hover reference to `goal` (yaw kept unless given); HOVER only.
  bool Goto(const Eigen::Vector3d& goal, std::optional<double> yaw, std::string* error);
  // One sample of a streamed trajectory at time t_s; HOVER only. Cancels a running goto.
  bool Track(double t_s, const Setpoint& sample, std::string* error);
  // One teleop sample with the dead-man held: the reference moves at `v_W` and turns at
  // `yaw_rate`; HOVER only. Teleop then has control until Release or its timeout (-> LAND).
  bool Teleop(double t_s, const Eigen::Vector3d& v_W, double yaw_rate, std::string* error);
  // The operator let go of the dead-man: the reference stops where it is.
  void ReleaseTeleop();
  bool teleop_active() const { return teleop_active_; }
  // Reference while flying (takeoff/hover/land), in world.
  const Setpoint& target() const { return target_; }
  bool motors_armed() const;

 private:
  void Go(delta_msg_FlightState s, double t, std::string why);
  SupervisorParams p_;
  delta_msg_FlightState state_ = delta_msg_FS_ARM_OFF;
  std::string reason_ = "start-up";
  double entered_s_ = 0.0, converged_since_ = -1.0;
  Setpoint target_;
  std::optional<Eigen::Vector3d> goal_;
  double track_stamp_s_ = -1e9;
  bool teleop_active_ = false;
  double teleop_stamp_s_ = -1e9, teleop_yaw_rate_ = 0.0;
  void MoveReference(double t, double dt);
  double last_update_s_ = 0.0;
};

}  // namespace delta::supervisor
