#include "delta/mode_supervisor/mode_supervisor_component.hpp"

namespace delta::mode_supervisor {

using namespace std::chrono_literals;

namespace {

template <class T>
supervision::Latest<T> Read(const runtime::InputPort<T>& port, runtime::Time now) {
  supervision::Latest<T> l;
  if (port.has_value()) l.value = port.value();
  l.fresh = port.valid(now);
  l.updated = port.updated();
  return l;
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
  manipulation_ = &d.Input<msg::ManipulationSetpoint>("manipulation", msg::topic::kManipulationSetpoint,
                                                      {.required = false, .max_age = 200ms});
  ground_ = &d.Input<msg::ActuatorCommand>("ground", msg::topic::kGroundCommand, {.required = false, .max_age = 100ms});
  // Published at 10 Hz by the bridge: three missed in a row and the board counts as unknown.
  board_status_ =
      &d.Input<msg::BoardStatus>("board_status", msg::topic::kBoardStatus, {.required = false, .max_age = 300ms});
  // The joint servos' loads, for the grasp's watch (the bridge publishes them at 10 Hz).
  servos_ = &d.Input<msg::ServoStates>("servos", msg::topic::kServoStates, {.required = false, .max_age = 500ms});
  board_ = &d.Output<msg::ActuatorCommand>("board", msg::topic::kBoardCommand);
  setpoint_ = &d.Output<msg::PoseSetpoint>("setpoint", msg::topic::kSetpoint);
  mode_ = &d.Output<msg::ModeState>("mode", msg::topic::kModeState);
  magnet_ = &d.Output<msg::MagnetCommand>("magnet", msg::topic::kMagnetCommand);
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
  teleop_roll_pitch_rate_ = d.Parameter<double>(
      "teleop.roll_pitch_rate_radps", 0.5,
      {.unit = "rad/s", .min = 0.0, .max = 5.0, .description = "standing: roll rate at full forward stick"});
  teleop_roll_yaw_rate_ = d.Parameter<double>(
      "teleop.roll_yaw_rate_radps", 0.3,
      {.unit = "rad/s", .min = 0.0, .max = 5.0, .description = "standing: steering rate at full yaw stick"});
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
  fallen_rad_ = d.Parameter<double>(
      "ground.fallen_rad", 0.8,
      {.unit = "rad",
       .min = 0.3,
       .max = 1.5,
       .description = "stood up, the link plane this far from vertical: fallen over, motors stopped"});
  handover_s_ = d.Parameter<double>(
      "handover_s", 0.3, {.unit = "s", .min = 0.0, .max = 5.0, .description = "thrust blend between allocators"});
  DeclareGraspParameters(d);
  robot_ = d.Parameter<std::string>("robot_description", DELTA_DEFAULT_ROBOT,
                                    {.description = "robot description YAML (joint count and limits)"});
  // On each flight allocator command (the control chain), and every 30 ms without one: the
  // failsafes run when the allocator stops.
  d.Step("supervise", [this](const runtime::TickContext& c) { return Tick(c); },
         {.period = 30ms, .trigger_input = "flight"});
}

void ModeSupervisorComponent::DeclareGraspParameters(runtime::Declarations& d) {
  grasp_load_ =
      d.Parameter<double>("grasp.hold_load_frac", 0.25,
                          {.min = 0.01,
                           .max = 1.0,
                           .description = "joint servo load (fraction of stall) that means the links hold the object"});
  grasp_hold_s_ =
      d.Parameter<double>("grasp.hold_s", 0.3,
                          {.unit = "s", .min = 0.05, .max = 5.0, .description = "that load this long: held (or lost)"});
  grasp_timeout_s_ = d.Parameter<double>(
      "grasp.timeout_s", 6.0, {.unit = "s", .min = 0.5, .max = 60.0, .description = "closing longer fails the grasp"});
  grasp_squeeze_m_ = d.Parameter<double>(
      "grasp.squeeze_m", 0.05,
      {.unit = "m", .min = 0.0, .max = 0.2, .description = "a grasp by width closes the links this much narrower"});
  grasp_mu_ = d.Parameter<double>(
      "grasp.friction_mu", 1.0,
      {.min = 0.05, .max = 3.0, .description = "friction of the grasped object on the links (payload pre-check)"});
  grasp_margin_ = d.Parameter<double>(
      "grasp.grip_margin", 2.0,
      {.min = 1.0, .max = 10.0, .description = "the squeeze must carry the object's weight this many times over"});
}

void ModeSupervisorComponent::Configure() {
  if (stand_profile_() != "min_jerk" && stand_profile_() != "linear") {
    throw runtime::ConfigError("mode_supervisor: stand.profile must be min_jerk or linear, got '" + stand_profile_() +
                               "'");
  }
  if (teleop_roll_pitch_rate_() > max_pitch_rate_() || teleop_roll_yaw_rate_() > max_yaw_rate_()) {
    throw runtime::ConfigError(
        "mode_supervisor: teleop.roll_pitch_rate_radps / roll_yaw_rate_radps must not exceed "
        "rolling.max_pitch_rate_radps / max_yaw_rate_radps (full stick would be refused)");
  }
  supervision::SupervisorConfig c;
  c.flight.takeoff_height_m = takeoff_height_m_();
  c.flight.goto_speed_mps = goto_speed_mps_();
  c.flight.takeoff_climb_speed_mps = climb_speed_mps_();
  c.ground.stand_duration_s = stand_duration_s_();
  c.ground.stand_shape =
      stand_profile_() == "linear" ? control::StandUpShape::kLinear : control::StandUpShape::kMinimumJerk;
  c.ground.max_pitch_rate_radps = max_pitch_rate_();
  c.ground.max_yaw_rate_radps = max_yaw_rate_();
  c.ground.fallen_rad = fallen_rad_();
  c.handover_s = handover_s_();
  c.low_voltage_V = low_voltage_V_();
  c.low_duration_s = low_duration_s_();
  c.teleop_speed_mps = teleop_speed_mps_();
  c.teleop_yaw_rate_radps = teleop_yaw_rate_radps_();
  c.teleop_roll_pitch_rate_radps = teleop_roll_pitch_rate_();
  c.teleop_roll_yaw_rate_radps = teleop_roll_yaw_rate_();
  c.grasp.hold_load_frac = grasp_load_();
  c.grasp.hold_s = grasp_hold_s_();
  c.grasp.timeout_s = grasp_timeout_s_();
  c.grasp_squeeze_m = grasp_squeeze_m_();
  c.grasp_friction_mu = grasp_mu_();
  c.grasp_grip_margin = grasp_margin_();
  core_ = std::make_unique<supervision::Supervisor>(c, model::LoadRobotDescription(robot_()));
}

supervision::SupervisorFrame ModeSupervisorComponent::ReadFrame(runtime::Time now) const {
  supervision::SupervisorFrame f;
  f.now = now;
  f.state = Read(*state_, now);
  f.imu = Read(*imu_, now);
  f.flight = Read(*flight_, now);
  f.ground = Read(*ground_, now);
  f.trajectory = Read(*trajectory_, now);
  f.battery = Read(*battery_, now);
  f.teleop = Read(*teleop_, now);
  f.manipulation = Read(*manipulation_, now);
  f.board_status = Read(*board_status_, now);
  f.servos = Read(*servos_, now);
  const auto requests = request_->received();
  f.requests.assign(requests.begin(), requests.end());
  return f;
}

runtime::StepStatus ModeSupervisorComponent::Tick(const runtime::TickContext& ctx) {
  const supervision::SupervisorOutput out = core_->Step(ReadFrame(ctx.now));
  if (out.board) board_->Publish(*out.board);
  if (out.setpoint) setpoint_->Publish(*out.setpoint);
  mode_->Publish(out.mode);
  if (out.magnet) magnet_->Publish(*out.magnet);
  if (ctx.log) {
    for (const auto& line : out.log) {
      ctx.log->log(line.level == supervision::LogLine::Level::kWarn ? spdlog::level::warn : spdlog::level::info, "{}",
                   line.text);
    }
  }
  return runtime::StepStatus::Ok(out.status);
}

}  // namespace delta::mode_supervisor
