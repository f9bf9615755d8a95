#pragma once
// DELTA's ground modes (paper, "Rolling Motion Generation", "Stand-up Motion"; the original
// RollingNavigator, original-platform.md section 2.5) and the baselink attitude reference of each:
//   FLYING   -> STANDING  stand: roll 0 -> pi/2 by the stand-up profile (min-jerk or linear)
//   STANDING -> ROLLING   roll w_pitch [w_yaw]: once standing (|tilt - pi/2| < 0.2 rad, profile
//                         done); the pitch target advances by w_pitch dt each tick while the wheel
//                         keeps up (|pitch error| < 0.2 rad, the original's update threshold),
//                         the yaw target by w_yaw dt (steering); no position feedback
//   STANDING/ROLLING -> DOWN  down: the link plane tilts back to horizontal by the same profile,
//                         keeping the wheel's in-plane angle and heading; `lying()` when done
//   DOWN (lying) -> FLYING    fly (the supervisor then takes off); DOWN (lying) -> STANDING: stand
// The reference is the desired baselink attitude R_WB = Rz(yaw) Ry(pitch) Rx(roll), i.e. the
// paper's CoG frame Rz(yaw) with the commanded roll/pitch R_CB = Ry(pitch) Rx(roll). While rolling
// the pitch grows without bound; the rotation stays well defined and is published as it is.
// Out-of-range rates are refused with the limit, never clamped.
#include <string>

#include <Eigen/Core>

#include "delta/control/stand_up_profile.hpp"
#include "delta/core/time.hpp"
#include "delta/msg/messages.hpp"

namespace delta::supervision {

struct GroundParams {
  double stand_duration_s = 5.0;
  control::StandUpShape stand_shape = control::StandUpShape::kMinimumJerk;
  double max_pitch_rate_radps = 1.0;     // rolling_max_pitch_ang_vel
  double max_yaw_rate_radps = 1.0;       // rolling_max_yaw_ang_vel
  double standing_converged_rad = 0.2;   // standing_baselink_roll_converged_thresh
  double pitch_update_thresh_rad = 0.2;  // rolling_pitch_update_thresh
  double lying_thresh_rad = 0.1;         // the plane this close to horizontal counts as lying
  // Once stood up (standing or rolling), the plane this far from vertical: fallen over (the
  // supervisor's ground failsafe). Rolling leans up to 0.4 rad, pushing a door 0.2.
  double fallen_rad = 0.8;
  // DOWN: once its profile has ended the thrust ramps to idle over this time and the frames take
  // the robot (a robot lighter than its description was held a few degrees up by the thrust).
  double rest_ramp_s = 1.0;
};

struct BaselinkReference {
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();   // roll, pitch, yaw (ZYX) of the desired baselink
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();  // their rates (feed-forward)
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();   // their accelerations
};

class GroundModeMachine {
 public:
  explicit GroundModeMachine(GroundParams p = {});
  // Requests; false and `error` when refused (the mode is unchanged). R_WB: measured attitude.
  bool Stand(core::Time now, const Eigen::Matrix3d& R_WB, std::string* error);
  bool Roll(core::Time now, double pitch_rate, double yaw_rate, const Eigen::Matrix3d& R_WB, std::string* error);
  bool Down(core::Time now, const Eigen::Matrix3d& R_WB, std::string* error);
  bool Fly(const Eigen::Matrix3d& R_WB, std::string* error);
  // Manipulation: the whole-body IK's baselink pitch and yaw (with feed-forward rates) replace the
  // rolling targets; standing (stand-up done) or rolling only, and within the rolling rate limits
  // since the previous reference (a jump is refused, not smoothed). Ends with Roll, Down or Abort.
  bool Manipulate(core::Time now, double pitch_rad, double pitch_rate, double yaw_rad, double yaw_rate,
                  const Eigen::Matrix3d& R_WB, std::string* error);
  bool manipulating() const { return manipulating_; }
  const BaselinkReference& reference() const { return ref_; }
  // Back to FLYING without a request (failsafe: motors stopped on the ground).
  void Abort(const std::string& why);
  // The reference at time t (advances the rolling targets; call once per tick).
  BaselinkReference Update(core::Time now, const Eigen::Matrix3d& R_WB);

  delta_msg_GroundMode mode() const { return mode_; }
  const std::string& reason() const { return reason_; }

  // Share of the ground allocator's thrust sent to the board: 1, ramping to 0 at the end of DOWN.
  double thrust_scale(core::Time now) const;
  // DOWN: the thrust ramps to idle from now (if not already), e.g. when the robot tips onto its
  // frames before the profile has ended.
  void Rest(core::Time now);
  bool lying(const Eigen::Matrix3d& R_WB) const;
  // Stood up since the last stand request (standing converged, or rolling) and now standing or
  // rolling with the link plane beyond `fallen_rad` from vertical.
  bool Fallen(const Eigen::Matrix3d& R_WB) const { return FallenLean(R_WB) > 0.0; }
  // The plane's lean from vertical when Fallen, else 0 (rad).
  double FallenLean(const Eigen::Matrix3d& R_WB) const;
  // What was implausible about the last Update's interval ("" if nothing): a negative one counts
  // as zero, a long one is integrated as it is (the reference then jumps; core/interval.hpp).
  const std::string& interval_problem() const { return interval_problem_; }
  // Rotation of the measured attitude away from the reference, in the reference CoG frame.
  static Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R_WB, const BaselinkReference& ref);

 private:
  double rest_from_s_ = 1e18;  // DOWN: when the thrust began to ramp to idle (if before the profile's end)
  bool Standing(double t, const Eigen::Matrix3d& R_WB) const;
  GroundParams p_;
  delta_msg_GroundMode mode_ = delta_msg_GM_FLYING;
  std::string reason_ = "flying (no ground mode)";
  control::StandUpProfile profile_{0.0, 0.0, 1.0, control::StandUpShape::kLinear};
  double t0_ = 0.0, last_t_ = 0.0;
  BaselinkReference ref_;
  // DOWN: the attitude is Rz(yaw) Rx(tilt(t)) Rz(spin) with the wheel's heading and in-plane angle
  // taken when lying down started.
  double down_yaw_ = 0.0, down_spin_ = 0.0;
  double pitch_rate_ = 0.0, yaw_rate_ = 0.0;
  bool manipulating_ = false;
  bool stood_ = false;  // standing converged (or rolling) since the last stand request
  double manipulated_at_s_ = 0.0;
  static constexpr double kMaxStepS = 0.1;  // three missed supervisor ticks
  std::string interval_problem_;
};

}  // namespace delta::supervision
