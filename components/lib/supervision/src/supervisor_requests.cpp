// The supervisor core's requests: mode commands, the streamed trajectory and teleop.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "delta/msg/reflect.hpp"
#include "delta/supervision/supervisor.hpp"

namespace delta::supervision {

namespace {

Request FromCommand(delta_msg_ModeCommandKind k) {
  switch (k) {
    case delta_msg_CMD_ARM:
      return Request::kArm;
    case delta_msg_CMD_DISARM:
      return Request::kDisarm;
    case delta_msg_CMD_TAKEOFF:
      return Request::kTakeoff;
    case delta_msg_CMD_LAND:
      return Request::kLand;
    case delta_msg_CMD_FORCE_LAND:
      return Request::kForceLand;
    case delta_msg_CMD_HALT:
      return Request::kHalt;
    default:
      return Request::kNone;
  }
}

}  // namespace

// Returns whether a request of the flight state machine was among them (it then ran this tick).
bool Supervisor::HandleRequests(const Tick& k) {
  bool handled = false;
  for (const auto& r : k.f.requests) {
    std::string error;
    last_request_id_ = r.request_id;
    // The pre-arm checks are read only by ARM: evaluated for it, not on every tick.
    SupervisorInputs with_checks;
    if (r.kind == delta_msg_CMD_ARM) {
      with_checks = k.in;
      with_checks.prearm_failure = FirstFailedPreArmCheck(PreArm(k.f, k.in));
    }
    last_accepted_ = HandleRequest(k, r.kind == delta_msg_CMD_ARM ? with_checks : k.in, r, &error);
    if (last_accepted_) ground_failsafe_ = false;
    last_error_ = error;
    if (!last_accepted_) {
      k.Log(LogLine::Level::kWarn, "request " + std::to_string(r.request_id) + " (" +
                                       std::string(msg::EnumName(r.kind)) + ") refused: " + error);
    }
    handled = handled || FromCommand(r.kind) != Request::kNone;
  }
  return handled;
}

bool Supervisor::HandleRequest(const Tick& k, const SupervisorInputs& in, const msg::ModeCommand& r,
                               std::string* error) {
  switch (r.kind) {
    case delta_msg_CMD_GOTO:
      if (r.arg_count != 3 && r.arg_count != 4) {
        *error = "goto: x y z [yaw] expected, got " + std::to_string(r.arg_count) + " values";
        return false;
      }
      return sm_.Goto(Eigen::Vector3d(r.args[0], r.args[1], r.args[2]),
                      r.arg_count == 4 ? std::optional<double>(r.args[3]) : std::nullopt, error);
    case delta_msg_CMD_JOINTS:
      return SetJointTargets(r, error);
    case delta_msg_CMD_GRASP:
      return Grasp(k, r, error);
    case delta_msg_CMD_RELEASE:
      return ReleaseGrasp(k, error);
    case delta_msg_CMD_MAGNET:
      return SwitchMagnet(k, r, error);
    case delta_msg_CMD_LOCOMOTION:
    case delta_msg_CMD_MANIPULATION:
      return SetMotionMode(k, r, error);
    case delta_msg_CMD_ROLL:
      if (motion_mode_ == delta_msg_MM_MANIPULATION) {
        *error = "roll: in MANIPULATION the base holds still; send locomotion first";
        return false;
      }
      return HandleGroundRequest(k, in, r, error);
    case delta_msg_CMD_STAND:
    case delta_msg_CMD_DOWN:
    case delta_msg_CMD_FLY:
      return HandleGroundRequest(k, in, r, error);
    default:
      break;
  }
  const Request req = FromCommand(r.kind);
  if (gm_.mode() != delta_msg_GM_FLYING && (req == Request::kTakeoff || req == Request::kLand)) {
    *error = std::string(msg::EnumName(r.kind)) + ": in the ground mode " + std::string(msg::EnumName(gm_.mode())) +
             "; down, then fly";
    return false;
  }
  if (req == Request::kNone) {
    *error = std::string(msg::EnumName(r.kind)) + ": not handled by the flight supervisor yet";
    return false;
  }
  return sm_.Update(k.f.now, in, req, error);
}

bool Supervisor::HandleGroundRequest(const Tick& k, const SupervisorInputs& in, const msg::ModeCommand& r,
                                     std::string* error) {
  // "CMD_STAND" -> "stand", as the user typed it.
  std::string verb(msg::EnumName(r.kind).substr(4));
  std::transform(verb.begin(), verb.end(), verb.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (sm_.state() != delta_msg_FS_ARM_ON) {
    *error = verb + ": arm first, on the ground (now " + std::string(msg::EnumName(sm_.state())) + ")";
    return false;
  }
  if (!k.f.state.value) {
    *error = verb + ": no robot state";
    return false;
  }
  // Standing hands the board to the ground allocator at once (SuperviseGround): without a current
  // command from it (not running, or just landed: it idles in flight) the motors would stop on the
  // first tick of the stand-up.
  if (const std::string problem = GroundCommandProblem(k.f); r.kind == delta_msg_CMD_STAND && !problem.empty()) {
    *error = verb + ": the ground allocator has no current command (" + problem + "); is it running?";
    return false;
  }
  const Eigen::Matrix3d R_WB = MeasuredAttitude(k.f);
  switch (r.kind) {
    case delta_msg_CMD_STAND:
      return gm_.Stand(k.f.now, R_WB, error);
    case delta_msg_CMD_ROLL:
      if (r.arg_count != 1 && r.arg_count != 2) {
        *error = "roll: PITCH_RATE [YAW_RATE] expected, got " + std::to_string(r.arg_count) + " values";
        return false;
      }
      return gm_.Roll(k.f.now, r.args[0], r.arg_count == 2 ? r.args[1] : 0.0, R_WB, error);
    case delta_msg_CMD_DOWN:
      return gm_.Down(k.f.now, R_WB, error);
    case delta_msg_CMD_FLY:
      if (!gm_.Fly(R_WB, error)) return false;
      // Lying in ARM_ON: the flight state machine takes off; the board command blends over.
      return sm_.Update(k.f.now, in, Request::kTakeoff, error);
    default:
      *error = verb + ": not a ground request";
      return false;
  }
}

std::string Supervisor::CheckJointTargets(const double* values, int count, const std::string& what,
                                          std::vector<double>& q) const {
  const double lower = desc_.joint.lower_rad, upper = desc_.joint.upper_rad;
  q.assign(values, values + count);
  for (int j = 0; j < count; ++j) {
    // A decimal typed from a printed limit (2.0944 for 2pi/3) is the limit: within this of one,
    // the input is taken as that limit (README); anything further out is refused.
    double& qj = q[static_cast<size_t>(j)];
    if (std::isfinite(qj) && qj > upper && qj <= upper + kJointLimitTolerance_rad) qj = upper;
    if (std::isfinite(qj) && qj < lower && qj >= lower - kJointLimitTolerance_rad) qj = lower;
    if (!std::isfinite(qj) || qj < lower || qj > upper) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "%s: q%d = %.9g rad outside the joint limits [%.9g, %.9g] (within %g rad of a limit counts as the "
                    "limit)",
                    what.c_str(), j + 1, values[j], lower, upper, kJointLimitTolerance_rad);
      return buf;
    }
  }
  return "";
}

bool Supervisor::JointsMayMove() const {
  const auto fs = sm_.state();
  return fs == delta_msg_FS_HOVER || fs == delta_msg_FS_ARM_OFF || fs == delta_msg_FS_ARM_ON;
}

bool Supervisor::SetJointTargets(const msg::ModeCommand& r, std::string* error) {
  const auto fs = sm_.state();
  if (!JointsMayMove()) {
    *error = std::string("joints: only while hovering or on the ground (now ") + std::string(msg::EnumName(fs)) + ")";
    return false;
  }
  if (motion_mode_ == delta_msg_MM_MANIPULATION) {
    *error = "joints: in MANIPULATION the whole-body IK sets the joints; send locomotion first";
    return false;
  }
  if (grasp_.engaged()) {
    *error = "joints: the grasp sets the joints (" + grasp_.status() + "); release first";
    return false;
  }
  const int n = desc_.joint_count();
  if (r.arg_count != n) {
    *error = "joints: " + std::to_string(n) + " angles expected, got " + std::to_string(r.arg_count);
    return false;
  }
  std::vector<double> q;
  *error = CheckJointTargets(r.args, n, "joints", q);
  if (!error->empty()) return false;
  joint_targets_ = q;
  return true;
}

void Supervisor::FollowTrajectory(const Tick& k) {
  if (!k.f.trajectory.fresh || !k.f.trajectory.updated) return;
  const auto& tr = *k.f.trajectory.value;
  supervision::Setpoint s;
  s.p = Eigen::Vector3d(tr.p_WC_m[0], tr.p_WC_m[1], tr.p_WC_m[2]);
  s.v = Eigen::Vector3d(tr.v_WC_mps[0], tr.v_WC_mps[1], tr.v_WC_mps[2]);
  s.a = Eigen::Vector3d(tr.a_WC_mps2[0], tr.a_WC_mps2[1], tr.a_WC_mps2[2]);
  s.yaw = tr.yaw_valid ? tr.yaw_rad : sm_.target().yaw;
  if (tr.yaw_valid) {
    s.yaw_rate = tr.yaw_rate_ff_radps;
    s.yaw_acc = tr.yaw_acc_ff_radps2;
  }
  std::string error;
  if (!tr.position_valid)
    error = "trajectory: sample without a position";
  else
    sm_.Track(k.f.now, s, &error);
  // Said once per kind of refusal, not at the stream's rate.
  if (!error.empty() && error != trajectory_error_) k.Log(LogLine::Level::kWarn, error);
  trajectory_error_ = error;
}

void Supervisor::HandleTeleop(const Tick& k) {
  if (!k.f.teleop.updated) {
    // The client died or the link dropped while its sticks rolled the robot: stop where it is.
    if (teleop_rolling_ && k.f.now.seconds() - teleop_roll_stamp_s_ > config_.flight.teleop_timeout_s)
      StopTeleopRoll(k, LogLine::Level::kWarn, "failsafe: teleop silent while it rolled the robot, rolling stopped");
    return;
  }
  const auto& tc = *k.f.teleop.value;
  std::string error;
  const Eigen::Vector3d lin(tc.linear[0], tc.linear[1], tc.linear[2]);
  if (!tc.deadman) {
    if (sm_.teleop_active()) sm_.ReleaseTeleop();
    if (teleop_rolling_) StopTeleopRoll(k, LogLine::Level::kInfo, "teleop: dead-man released, rolling stopped");
    return;
  }
  // Normalised sticks: a value outside [-1, 1] is a broken client, not a request to go faster.
  if (!lin.allFinite() || lin.cwiseAbs().maxCoeff() > 1.0 || !std::isfinite(tc.angular[2]) ||
      std::abs(tc.angular[2]) > 1.0) {
    char b[160];
    std::snprintf(
        b, sizeof b,
        "teleop: sample outside the normalised range [-1, 1] (linear %g %g %g, angular z %g): ignored, reference held",
        lin.x(), lin.y(), lin.z(), tc.angular[2]);
    error = b;
    if (sm_.teleop_active()) sm_.ReleaseTeleop();
    if (teleop_rolling_) StopTeleopRoll(k, LogLine::Level::kWarn, "teleop: bad sample, rolling stopped");
  } else if (motion_mode_ == delta_msg_MM_MANIPULATION) {
    teleop_rolling_ = false;   // the IK has the base now
    sm_.TeleopAlive(k.f.now);  // the IK/teleop component turns the sticks into end-effector motion
  } else if (gm_.mode() == delta_msg_GM_STANDING || gm_.mode() == delta_msg_GM_ROLLING) {
    TeleopRoll(k, lin.x(), tc.angular[2], &error);
  } else {
    sm_.Teleop(k.f.now, lin * config_.teleop_speed_mps, tc.angular[2] * config_.teleop_yaw_rate_radps, &error);
  }
  if (!error.empty() && error != teleop_error_) k.Log(LogLine::Level::kWarn, error);
  teleop_error_ = error;
}

void Supervisor::TeleopRoll(const Tick& k, double forward, double yaw, std::string* error) {
  // Centred sticks leave a standing robot standing; they stop one the sticks were rolling.
  if (!teleop_rolling_ && forward == 0.0 && yaw == 0.0) return;
  if (sm_.state() != delta_msg_FS_ARM_ON || !k.f.state.value) {
    *error = "teleop: the sticks roll the robot once it is armed and stands";
    return;
  }
  std::string why;
  if (!gm_.Roll(k.f.now, forward * config_.teleop_roll_pitch_rate_radps, yaw * config_.teleop_roll_yaw_rate_radps,
                MeasuredAttitude(k.f), &why)) {
    // Stable text (the ground machine's carries the tilt): said once, not at the stream's rate.
    *error = "teleop: the sticks roll the robot once it stands (now " + std::string(msg::EnumName(gm_.mode())) + ")";
    return;
  }
  teleop_rolling_ = true;
  teleop_roll_stamp_s_ = k.f.now.seconds();
}

void Supervisor::StopTeleopRoll(const Tick& k, LogLine::Level level, const std::string& why) {
  teleop_rolling_ = false;
  std::string ignored;
  if (gm_.mode() == delta_msg_GM_ROLLING && k.f.state.value &&
      gm_.Roll(k.f.now, 0.0, 0.0, MeasuredAttitude(k.f), &ignored))
    k.Log(level, why);
}

}  // namespace delta::supervision
