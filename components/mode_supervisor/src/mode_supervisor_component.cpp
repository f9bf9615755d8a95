#include "delta/mode_supervisor/mode_supervisor_component.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "delta/control/allocation_frame.hpp"

namespace delta::mode_supervisor {

using namespace std::chrono_literals;

namespace {

supervision::Request FromCommand(delta_msg_ModeCommandKind k) {
  switch (k) {
    case delta_msg_CMD_ARM:
      return supervision::Request::kArm;
    case delta_msg_CMD_DISARM:
      return supervision::Request::kDisarm;
    case delta_msg_CMD_TAKEOFF:
      return supervision::Request::kTakeoff;
    case delta_msg_CMD_LAND:
      return supervision::Request::kLand;
    case delta_msg_CMD_FORCE_LAND:
      return supervision::Request::kForceLand;
    case delta_msg_CMD_HALT:
      return supervision::Request::kHalt;
    default:
      return supervision::Request::kNone;
  }
}

// Thresholds a few times the twin's (and a typical MEMS IMU's) noise plus bias.
bool ImuAtRest(const msg::ImuSample& m) {
  const Eigen::Vector3d acc(m.acc_mps2[0], m.acc_mps2[1], m.acc_mps2[2]),
      gyro(m.gyro_radps[0], m.gyro_radps[1], m.gyro_radps[2]);
  return m.acc_valid && m.gyro_valid && std::abs(acc.norm() - 9.80665) < 0.4 && gyro.norm() < 0.05;
}

double YawOf(const double* q_wxyz) {
  const double w = q_wxyz[0], x = q_wxyz[1], y = q_wxyz[2], z = q_wxyz[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace

void ModeSupervisorComponent::Declare(runtime::Declarations& d) {
  state_ = &d.Input<msg::RobotState>("state", msg::topic::kRobotState, {.required = false, .max_age = 500ms});
  imu_ = &d.Input<msg::ImuSample>("imu", msg::topic::kImu, {.required = false, .max_age = 100ms});
  flight_ = &d.Input<msg::ActuatorCommand>("flight", msg::topic::kFlightCommand, {.required = false, .max_age = 100ms});
  request_ = &d.Input<msg::ModeCommand>("request", msg::topic::kModeCommand, {.required = false, .queue = 8});
  trajectory_ =
      &d.Input<msg::PoseSetpoint>("trajectory", msg::topic::kTrajectory, {.required = false, .max_age = 200ms});
  battery_ = &d.Input<msg::BatteryState>("battery", msg::topic::kBattery, {.required = false, .max_age = 1s});
  teleop_ = &d.Input<msg::TeleopCommand>("teleop", msg::topic::kTeleop, {.required = false});
  ground_ = &d.Input<msg::ActuatorCommand>("ground", msg::topic::kGroundCommand, {.required = false, .max_age = 100ms});
  // Published at 10 Hz by the bridge: three missed in a row and the board counts as unknown.
  board_status_ =
      &d.Input<msg::BoardStatus>("board_status", msg::topic::kBoardStatus, {.required = false, .max_age = 300ms});
  board_ = &d.Output<msg::ActuatorCommand>("board", msg::topic::kBoardCommand);
  setpoint_ = &d.Output<msg::PoseSetpoint>("setpoint", msg::topic::kSetpoint);
  mode_ = &d.Output<msg::ModeState>("mode", msg::topic::kModeState);
  takeoff_height_m_ = d.Parameter<double>(
      "takeoff_height_m", 0.8, {.unit = "m", .min = 0.1, .max = 5.0, .description = "takeoff height above the start"});
  climb_speed_mps_ = d.Parameter<double>(
      "takeoff_climb_speed_mps", 0.2,
      {.unit = "m/s", .min = 0.05, .max = 2.0, .description = "peak speed of the minimum-jerk take-off climb"});
  goto_speed_mps_ = d.Parameter<double>(
      "goto_speed_mps", 0.5, {.unit = "m/s", .min = 0.05, .max = 3.0, .description = "speed of the reference on goto"});
  // 3.5 V per cell of the original 6S pack under load.
  low_voltage_V_ = d.Parameter<double>(
      "battery.low_voltage_V", 21.0, {.unit = "V", .min = 0.0, .max = 60.0, .description = "land below this voltage"});
  low_duration_s_ =
      d.Parameter<double>("battery.low_duration_s", 2.0,
                          {.unit = "s", .min = 0.0, .max = 60.0, .description = "for this long (load sags)"});
  teleop_speed_mps_ =
      d.Parameter<double>("teleop.max_speed_mps", 0.5,
                          {.unit = "m/s", .min = 0.0, .max = 3.0, .description = "reference speed at full stick"});
  teleop_yaw_rate_radps_ =
      d.Parameter<double>("teleop.max_yaw_rate_radps", 0.5,
                          {.unit = "rad/s", .min = 0.0, .max = 3.0, .description = "yaw rate at full stick"});
  stand_duration_s_ = d.Parameter<double>("stand.duration_s", 5.0,
                                          {.unit = "s", .min = 0.5, .max = 60.0, .description = "stand-up time t1"});
  stand_profile_ = d.Parameter<std::string>("stand.profile", "min_jerk",
                                            {.description = "stand-up roll profile: min_jerk or linear"});
  max_pitch_rate_ =
      d.Parameter<double>("rolling.max_pitch_rate_radps", 1.0,
                          {.unit = "rad/s", .min = 0.0, .max = 5.0, .description = "largest roll command"});
  max_yaw_rate_ =
      d.Parameter<double>("rolling.max_yaw_rate_radps", 1.0,
                          {.unit = "rad/s", .min = 0.0, .max = 5.0, .description = "largest steering command"});
  handover_s_ = d.Parameter<double>(
      "handover_s", 0.3, {.unit = "s", .min = 0.0, .max = 5.0, .description = "thrust blend between allocators"});
  robot_ = d.Parameter<std::string>("robot_description", DELTA_DEFAULT_ROBOT,
                                    {.description = "robot description YAML (joint count and limits)"});
  d.Step("supervise", [this](const runtime::TickContext& c) { return Tick(c); }, {.period = 10ms});
}

void ModeSupervisorComponent::Configure() {
  if (stand_profile_() != "min_jerk" && stand_profile_() != "linear") {
    throw runtime::ConfigError("mode_supervisor: stand.profile must be min_jerk or linear, got '" + stand_profile_() +
                               "'");
  }
  supervision::SupervisorParams p;
  p.takeoff_height_m = takeoff_height_m_();
  p.goto_speed_mps = goto_speed_mps_();
  p.takeoff_climb_speed_mps = climb_speed_mps_();
  sm_ = std::make_unique<supervision::FlightStateMachine>(p);
  desc_ = std::make_unique<model::RobotDescription>(model::LoadRobotDescription(robot_()));
  supervision::GroundParams g;
  g.stand_duration_s = stand_duration_s_();
  g.stand_shape = stand_profile_() == "linear" ? control::StandUpShape::kLinear : control::StandUpShape::kMinimumJerk;
  g.max_pitch_rate_radps = max_pitch_rate_();
  g.max_yaw_rate_radps = max_yaw_rate_();
  gm_ = std::make_unique<supervision::GroundModeMachine>(g);
  blend_ = std::make_unique<supervision::CommandBlend>(handover_s_());
}

Eigen::Matrix3d ModeSupervisorComponent::MeasuredAttitude() const {
  const auto& s = state_->value();
  return Eigen::Quaterniond(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]).normalized().toRotationMatrix();
}

supervision::SupervisorInputs ModeSupervisorComponent::ReadInputs(const runtime::TickContext& ctx) {
  supervision::SupervisorInputs in;
  if (state_->valid(ctx.now)) {
    const auto& s = state_->value();
    in.estimator_healthy = s.valid && s.health == delta_msg_EST_OK;
    in.estimator_reason = s.health_reason;
    in.p_W = Eigen::Vector3d(s.p_WC_m[0], s.p_WC_m[1], s.p_WC_m[2]);
    in.v_W = Eigen::Vector3d(s.v_WC_mps[0], s.v_WC_mps[1], s.v_WC_mps[2]);
    in.yaw = YawOf(s.q_WC);
  } else {
    in.estimator_reason = state_->has_value() ? "robot state stale" : "no robot state";
  }
  // A safe value (stage NONE: the allocator's own inputs are stale or its step failed) means zero
  // thrust and is acted on at once; solver failures with a fallback stage only when repeated.
  if (flight_->valid(ctx.now) && flight_->updated())
    failed_allocations_ = flight_->value().solver_ok ? 0 : failed_allocations_ + 1;
  if (!flight_->valid(ctx.now)) {
    in.allocator_reason = "flight allocator command stale";
  } else if (flight_->value().stage == delta_msg_STAGE_NONE) {
    in.allocator_reason = "flight allocator publishes its safe value (its inputs are stale or it failed)";
  } else if (failed_allocations_ >= kMaxFailedAllocations) {
    in.allocator_reason = "flight allocation failed " + std::to_string(failed_allocations_) + " times in a row";
  } else {
    in.allocator_alive = true;
  }
  in.board_arm = supervision::BoardArmFrom(board_status_->valid(ctx.now), board_status_->value());
  in.imu_at_rest = imu_->valid(ctx.now) && ImuAtRest(imu_->value());
  if (state_->valid(ctx.now) && state_->value().contact_valid) in.contact_z_m = state_->value().p_WContact_m[2];
  if (flight_->valid(ctx.now)) {
    const auto& f = flight_->value();
    in.thrust_N = 0.0;
    for (int i = 0; i < f.rotor_count; ++i) in.thrust_N += f.thrust_N[i];
  }
  const double t = ctx.now.seconds();
  const bool low =
      battery_->valid(ctx.now) && battery_->value().voltage_valid && battery_->value().voltage_V < low_voltage_V_();
  if (!low)
    low_since_s_ = -1.0;
  else if (low_since_s_ < 0)
    low_since_s_ = t;
  in.battery_low = low && t - low_since_s_ >= low_duration_s_();
  return in;
}

supervision::PreArmInputs ModeSupervisorComponent::PreArm(const runtime::TickContext& ctx,
                                                          const supervision::SupervisorInputs& in) const {
  supervision::PreArmInputs p;
  p.estimator_healthy = in.estimator_healthy;
  p.estimator_reason = in.estimator_reason;
  p.board_status_fresh = board_status_->valid(ctx.now);
  if (p.board_status_fresh) {
    p.board_link_up = board_status_->value().link_up;
    p.board_error = board_status_->value().last_error;
    p.board_refused_topics = static_cast<int>(board_status_->value().refused_topics);
  }
  p.board_arm = in.board_arm;
  p.battery_fresh = battery_->valid(ctx.now);
  if (p.battery_fresh) {
    p.battery_voltage_valid = battery_->value().voltage_valid;
    p.battery_V = battery_->value().voltage_V;
  }
  p.low_voltage_V = low_voltage_V_();
  p.joints_expected = desc_->joint_count();
  p.gimbals_expected = desc_->link_count();
  if (state_->valid(ctx.now)) {
    const auto& s = state_->value();
    p.joints_rad.assign(s.joint_angle_rad, s.joint_angle_rad + s.joint_count);
    p.gimbal_count = s.gimbal_count;
  }
  p.joint_lower_rad = desc_->joint.lower_rad;
  p.joint_upper_rad = desc_->joint.upper_rad;
  // The servos hold a commanded limit to within their resolution (4096 counts per turn, 2:1).
  p.joint_tolerance_rad = 0.01;
  p.allocator_fresh = flight_->valid(ctx.now);
  if (p.allocator_fresh) {
    const auto& f = flight_->value();
    p.allocator_solving = f.solver_ok && f.stage != delta_msg_STAGE_NONE;
    p.allocator_reason =
        std::string("stage ") + std::string(msg::EnumName(f.stage)) + (f.solver_ok ? "" : ", solver failed");
  }
  return p;
}

bool ModeSupervisorComponent::SetJointTargets(const msg::ModeCommand& r, std::string* error) {
  const auto fs = sm_->state();
  if (fs != delta_msg_FS_HOVER && fs != delta_msg_FS_ARM_OFF && fs != delta_msg_FS_ARM_ON) {
    *error = std::string("joints: only while hovering or on the ground (now ") + std::string(msg::EnumName(fs)) + ")";
    return false;
  }
  const int n = desc_->joint_count();
  if (r.arg_count != n) {
    *error = "joints: " + std::to_string(n) + " angles expected, got " + std::to_string(r.arg_count);
    return false;
  }
  std::vector<double> q(r.args, r.args + n);
  for (int j = 0; j < n; ++j) {
    // A decimal typed from a printed limit (2.0944 for 2pi/3) is the limit: within this of one,
    // the input is taken as that limit (README); anything further out is refused.
    double& qj = q[static_cast<size_t>(j)];
    if (std::isfinite(qj) && qj > desc_->joint.upper_rad && qj <= desc_->joint.upper_rad + kJointLimitTolerance_rad)
      qj = desc_->joint.upper_rad;
    if (std::isfinite(qj) && qj < desc_->joint.lower_rad && qj >= desc_->joint.lower_rad - kJointLimitTolerance_rad)
      qj = desc_->joint.lower_rad;
    if (!std::isfinite(qj) || qj < desc_->joint.lower_rad || qj > desc_->joint.upper_rad) {
      char buf[200];
      std::snprintf(
          buf, sizeof buf,
          "joints: q%d = %.9g rad outside the joint limits [%.9g, %.9g] (within %g rad of a limit counts as the limit)",
          j + 1, r.args[j], desc_->joint.lower_rad, desc_->joint.upper_rad, kJointLimitTolerance_rad);
      *error = buf;
      return false;
    }
  }
  joint_targets_ = q;
  return true;
}

bool ModeSupervisorComponent::HandleRequest(double t, const supervision::SupervisorInputs& in,
                                            const msg::ModeCommand& r, std::string* error) {
  switch (r.kind) {
    case delta_msg_CMD_GOTO:
      if (r.arg_count != 3 && r.arg_count != 4) {
        *error = "goto: x y z [yaw] expected, got " + std::to_string(r.arg_count) + " values";
        return false;
      }
      return sm_->Goto(Eigen::Vector3d(r.args[0], r.args[1], r.args[2]),
                       r.arg_count == 4 ? std::optional<double>(r.args[3]) : std::nullopt, error);
    case delta_msg_CMD_JOINTS:
      return SetJointTargets(r, error);
    case delta_msg_CMD_LOCOMOTION:
    case delta_msg_CMD_MANIPULATION:
      // The motion flag; manipulation itself (whole-body IK, end-effector targets) comes later.
      motion_mode_ = r.kind == delta_msg_CMD_MANIPULATION ? delta_msg_MM_MANIPULATION : delta_msg_MM_LOCOMOTION;
      return true;
    case delta_msg_CMD_ROLL:
      if (motion_mode_ == delta_msg_MM_MANIPULATION) {
        *error = "roll: in MANIPULATION the base holds still; send locomotion first";
        return false;
      }
      return HandleGroundRequest(t, in, r, error);
    case delta_msg_CMD_STAND:
    case delta_msg_CMD_DOWN:
    case delta_msg_CMD_FLY:
      return HandleGroundRequest(t, in, r, error);
    default:
      break;
  }
  const supervision::Request req = FromCommand(r.kind);
  if (gm_->mode() != delta_msg_GM_FLYING &&
      (req == supervision::Request::kTakeoff || req == supervision::Request::kLand)) {
    *error = std::string(msg::EnumName(r.kind)) + ": in the ground mode " + std::string(msg::EnumName(gm_->mode())) +
             "; down, then fly";
    return false;
  }
  if (req == supervision::Request::kNone) {
    *error = std::string(msg::EnumName(r.kind)) + ": not handled by the flight supervisor yet";
    return false;
  }
  return sm_->Update(t, in, req, error);
}

bool ModeSupervisorComponent::HandleGroundRequest(double t, const supervision::SupervisorInputs& in,
                                                  const msg::ModeCommand& r, std::string* error) {
  // "CMD_STAND" -> "stand", as the user typed it.
  std::string verb(msg::EnumName(r.kind).substr(4));
  std::transform(verb.begin(), verb.end(), verb.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (sm_->state() != delta_msg_FS_ARM_ON) {
    *error = verb + ": arm first, on the ground (now " + std::string(msg::EnumName(sm_->state())) + ")";
    return false;
  }
  if (!state_->has_value()) {
    *error = verb + ": no robot state";
    return false;
  }
  const Eigen::Matrix3d R_WB = MeasuredAttitude();
  switch (r.kind) {
    case delta_msg_CMD_STAND:
      return gm_->Stand(t, R_WB, error);
    case delta_msg_CMD_ROLL:
      if (r.arg_count != 1 && r.arg_count != 2) {
        *error = "roll: PITCH_RATE [YAW_RATE] expected, got " + std::to_string(r.arg_count) + " values";
        return false;
      }
      return gm_->Roll(t, r.args[0], r.arg_count == 2 ? r.args[1] : 0.0, R_WB, error);
    case delta_msg_CMD_DOWN:
      return gm_->Down(t, R_WB, error);
    case delta_msg_CMD_FLY:
      if (!gm_->Fly(R_WB, error)) return false;
      // Lying in ARM_ON: the flight state machine takes off; the board command blends over.
      return sm_->Update(t, in, supervision::Request::kTakeoff, error);
    default:
      *error = verb + ": not a ground request";
      return false;
  }
}

void ModeSupervisorComponent::SuperviseGround(double t, const supervision::SupervisorInputs& in,
                                              const runtime::TickContext& ctx) {
  // Resting at the end of DOWN the frames carry the robot and the allocator's thrust is not sent:
  // its failures there (a lying robot is not its problem) are no reason to stop.
  // Near the end of DOWN the robot may tip onto its frames faster than the profile: failures
  // there start the rest at once instead of stopping the motors.
  const bool nearly_down = gm_->mode() == delta_msg_GM_DOWN && state_->has_value() &&
                           control::PlaneTilt(MeasuredAttitude()) < kNearlyLyingRad;
  if (nearly_down && ground_->valid(ctx.now) && !ground_->value().solver_ok) gm_->Rest(t);
  const bool resting = gm_->mode() == delta_msg_GM_DOWN && (gm_->thrust_scale(t) < 1.0 || nearly_down);
  if (ground_->valid(ctx.now) && ground_->updated())
    failed_ground_allocations_ = ground_->value().solver_ok || resting ? 0 : failed_ground_allocations_ + 1;
  if (gm_->mode() == delta_msg_GM_FLYING) return;
  // On the ground the safe action is to stop the motors: the frames carry the robot.
  std::string why;
  if (!in.estimator_healthy)
    why = "failsafe: estimator unhealthy (" + in.estimator_reason + "), motors stopped on the ground";
  else if (!ground_->valid(ctx.now))
    why = "failsafe: ground allocator command stale, motors stopped on the ground";
  else if (ground_->value().stage == delta_msg_STAGE_NONE)
    why = "failsafe: ground allocator publishes its safe value, motors stopped on the ground";
  else if (failed_ground_allocations_ >= kMaxFailedAllocations) {
    why = "failsafe: ground allocation failed " + std::to_string(failed_ground_allocations_) +
          " times in a row, motors stopped on the ground";
  }
  if (sm_->state() != delta_msg_FS_ARM_ON) why = "left ARM_ON (" + sm_->reason() + ")";
  if (!why.empty()) {
    if (sm_->state() == delta_msg_FS_ARM_ON) sm_->Update(t, in, supervision::Request::kHalt, nullptr);
    gm_->Abort(why);
    ground_failsafe_ = true;
    ground_failsafe_reason_ = why;
    if (ctx.log) ctx.log->warn("{}", why);
  }
}

void ModeSupervisorComponent::PublishBoardCommand(const runtime::TickContext& ctx) {
  const auto fs = sm_->state();
  // STOP: touched down, the flight allocator's thrust ramps to idle.
  const bool flying =
      fs == delta_msg_FS_TAKEOFF || fs == delta_msg_FS_HOVER || fs == delta_msg_FS_LAND || fs == delta_msg_FS_STOP;
  // Idle-armed on the ground, the allocator's numbers in flight, nothing while force landing (the
  // stale stream makes the bridge send FORCE_LANDING), disarmed otherwise.
  if (fs == delta_msg_FS_FORCE_LANDING) return;
  msg::ActuatorCommand c{};
  const bool on_ground_control = gm_->mode() != delta_msg_GM_FLYING && ground_->has_value();
  if (flying && flight_->has_value()) {
    c = flight_->value();
    for (int i = 0; i < c.rotor_count; ++i) c.thrust_N[i] *= sm_->thrust_scale();
  } else if (on_ground_control) {
    c = ground_->value();
    for (int i = 0; i < c.rotor_count; ++i) c.thrust_N[i] *= gm_->thrust_scale(ctx.now.seconds());
  }
  c.rotor_count = c.rotor_count ? c.rotor_count : static_cast<uint8_t>(desc_->link_count());
  c.armed = sm_->motors_armed();
  c.allocator =
      flying ? delta_msg_ALLOC_FLIGHT : (on_ground_control ? delta_msg_ALLOC_GROUND : delta_msg_ALLOC_SUPERVISOR_SAFE);
  if (!flying && !on_ground_control) {
    for (auto& th : c.thrust_N) th = 0.0;
  }
  c.joint_targets_valid = !joint_targets_.empty();
  c.joint_count = static_cast<uint8_t>(joint_targets_.size());
  for (size_t j = 0; j < joint_targets_.size(); ++j) c.joint_target_rad[j] = joint_targets_[j];
  c.header.sample_stamp_ns = flying || on_ground_control ? c.header.sample_stamp_ns : ctx.now.ns;
  blend_->Apply(ctx.now.seconds(), c);
  board_->Publish(c);
}

void ModeSupervisorComponent::HandleTeleop(const runtime::TickContext& ctx) {
  if (!teleop_->updated()) return;
  const auto& tc = teleop_->value();
  std::string error;
  const Eigen::Vector3d lin(tc.linear[0], tc.linear[1], tc.linear[2]);
  if (!tc.deadman) {
    if (sm_->teleop_active()) sm_->ReleaseTeleop();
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
    if (sm_->teleop_active()) sm_->ReleaseTeleop();
  } else {
    sm_->Teleop(ctx.now.seconds(), lin * teleop_speed_mps_(), tc.angular[2] * teleop_yaw_rate_radps_(), &error);
  }
  if (ctx.log && !error.empty() && error != teleop_error_) ctx.log->warn("{}", error);
  teleop_error_ = error;
}

bool ModeSupervisorComponent::BoardKnownAtStartUp(const runtime::TickContext& ctx,
                                                  const supervision::SupervisorInputs& in) {
  if (board_adopted_) return true;
  if (!ticked_) first_tick_ = ctx.now;
  ticked_ = true;
  // Commanding "disarmed" to a board a dead predecessor left flying would drop the robot: learn
  // the board's state first (the bridge's status comes at 10 Hz), for at most kStartUpWait.
  if (board_status_->valid(ctx.now)) {
    board_adopted_ = true;
    // Standing or rolling (the link plane within ~45 deg of vertical): no flight looks like that.
    const bool on_frames =
        in.estimator_healthy && state_->has_value() && control::PlaneTilt(MeasuredAttitude()) > kOnFramesTiltRad;
    if (sm_->AdoptArmedBoard(ctx.now.seconds(), in.board_arm, on_frames) && ctx.log) ctx.log->warn("{}", sm_->reason());
  } else if (ctx.now - first_tick_ >= kStartUpWait) {
    board_adopted_ = true;
    if (ctx.log) ctx.log->info("no board status within {} ms of start-up: commanding disarmed", kStartUpWait.count());
  }
  return board_adopted_;
}

runtime::StepStatus ModeSupervisorComponent::Tick(const runtime::TickContext& ctx) {
  const supervision::SupervisorInputs in = ReadInputs(ctx);
  const bool board_known = BoardKnownAtStartUp(ctx, in);
  const auto state_before = sm_->state();
  const auto ground_before = gm_->mode();
  const double t = ctx.now.seconds();
  bool handled = false;
  for (const auto& r : request_->received()) {
    std::string error;
    last_request_id_ = r.request_id;
    // The pre-arm checks are read only by ARM: evaluated for it, not on every tick.
    supervision::SupervisorInputs with_checks;
    if (r.kind == delta_msg_CMD_ARM) {
      with_checks = in;
      with_checks.prearm_failure = supervision::FirstFailedPreArmCheck(PreArm(ctx, in));
    }
    last_accepted_ = HandleRequest(t, r.kind == delta_msg_CMD_ARM ? with_checks : in, r, &error);
    if (last_accepted_) ground_failsafe_ = false;
    last_error_ = error;
    if (ctx.log && !last_accepted_)
      ctx.log->warn("request {} ({}) refused: {}", r.request_id, msg::EnumName(r.kind), error);
    handled = handled || FromCommand(r.kind) != supervision::Request::kNone;
  }
  if (trajectory_->valid(ctx.now) && trajectory_->updated()) {
    const auto& tr = trajectory_->value();
    supervision::Setpoint s;
    s.p = Eigen::Vector3d(tr.p_WC_m[0], tr.p_WC_m[1], tr.p_WC_m[2]);
    s.v = Eigen::Vector3d(tr.v_WC_mps[0], tr.v_WC_mps[1], tr.v_WC_mps[2]);
    s.a = Eigen::Vector3d(tr.a_WC_mps2[0], tr.a_WC_mps2[1], tr.a_WC_mps2[2]);
    s.yaw = tr.yaw_valid ? tr.yaw_rad : sm_->target().yaw;
    std::string error;
    if (!tr.position_valid)
      error = "trajectory: sample without a position";
    else
      sm_->Track(t, s, &error);
    // Said once per kind of refusal, not at the stream's rate.
    if (ctx.log && !error.empty() && error != trajectory_error_) ctx.log->warn("{}", error);
    trajectory_error_ = error;
  }
  HandleTeleop(ctx);
  if (!handled) sm_->Update(t, in, supervision::Request::kNone, nullptr);
  // An allocator's failure count starts from zero when it takes control.
  if (sm_->state() == delta_msg_FS_TAKEOFF && state_before != delta_msg_FS_TAKEOFF) failed_allocations_ = 0;
  if (gm_->mode() == delta_msg_GM_STANDING && ground_before == delta_msg_GM_FLYING) failed_ground_allocations_ = 0;
  SuperviseGround(t, in, ctx);
  if (board_known) PublishBoardCommand(ctx);
  // Every transition in the log, failsafes as warnings (a user reading the log after a drill).
  if (ctx.log && sm_->state() != state_before) {
    const bool bad = sm_->state() == delta_msg_FS_FORCE_LANDING || sm_->reason().rfind("failsafe", 0) == 0;
    ctx.log->log(bad ? spdlog::level::warn : spdlog::level::info, "{} -> {}: {}", msg::EnumName(state_before),
                 msg::EnumName(sm_->state()), sm_->reason());
  }
  const auto fs = sm_->state();
  const bool flying =
      fs == delta_msg_FS_TAKEOFF || fs == delta_msg_FS_HOVER || fs == delta_msg_FS_LAND || fs == delta_msg_FS_STOP;
  if (gm_->mode() != delta_msg_GM_FLYING && state_->has_value()) {
    const supervision::BaselinkReference ref = gm_->Update(t, MeasuredAttitude());
    msg::PoseSetpoint sp{};
    sp.header.sample_stamp_ns = ctx.now.ns;
    sp.baselink_rpy_valid = true;
    for (int k = 0; k < 3; ++k) {
      sp.rpy_WB_rad[k] = ref.rpy[k];
      sp.rpy_rate_WB_radps[k] = ref.rate[k];
      sp.rpy_acc_WB_radps2[k] = ref.acc[k];
    }
    setpoint_->Publish(sp);
  } else if (flying) {
    const supervision::Setpoint& target = sm_->target();
    msg::PoseSetpoint sp{};
    sp.header.sample_stamp_ns = ctx.now.ns;
    sp.position_valid = true;
    for (int k = 0; k < 3; ++k) {
      sp.p_WC_m[k] = target.p[k];
      sp.v_WC_mps[k] = target.v[k];
      sp.a_WC_mps2[k] = target.a[k];
    }
    sp.yaw_valid = true;
    sp.yaw_rad = target.yaw;
    sp.hold_integrators = sm_->hold_integrators();
    setpoint_->Publish(sp);
  }
  msg::ModeState m{};
  m.header.sample_stamp_ns = ctx.now.ns;
  m.flight_state = fs;
  m.ground_mode = gm_->mode();
  m.motion_mode = motion_mode_;
  m.active_allocator = flying ? delta_msg_ALLOC_FLIGHT
                              : (gm_->mode() != delta_msg_GM_FLYING ? delta_msg_ALLOC_GROUND : delta_msg_ALLOC_NONE);
  // A ground failsafe halts the motors; its reason stays visible until the next transition.
  const bool ground_reason = gm_->mode() != delta_msg_GM_FLYING || (ground_failsafe_ && fs == delta_msg_FS_ARM_OFF);
  const std::string& reason = gm_->mode() != delta_msg_GM_FLYING ? gm_->reason()
                              : ground_reason                    ? ground_failsafe_reason_
                                                                 : sm_->reason();
  m.board_arm = in.board_arm;
  // ARM_OFF is only what the supervisor commands: until the board has acknowledged it, say so.
  const std::string shown =
      fs == delta_msg_FS_ARM_OFF && in.board_arm != delta_msg_BOARD_DISARMED
          ? reason + "; board not confirmed disarmed (" + std::string(msg::EnumName(in.board_arm)) + ")"
          : reason;
  std::snprintf(m.last_transition_reason, sizeof m.last_transition_reason, "%s", shown.c_str());
  m.last_request_id = last_request_id_;
  m.last_request_accepted = last_accepted_;
  std::snprintf(m.last_request_error, sizeof m.last_request_error, "%s", last_error_.c_str());
  mode_->Publish(m);
  return runtime::StepStatus::Ok(std::string(msg::EnumName(fs)) + " (" + std::string(msg::EnumName(in.board_arm)) +
                                 "): " + sm_->reason());
}

}  // namespace delta::mode_supervisor
