#include "delta/mode_supervisor/mode_supervisor_component.hpp"

#include <cstdio>

namespace delta::supervisor {

using namespace std::chrono_literals;

namespace {

Request FromCommand(delta_msg_ModeCommandKind k) {
  switch (k) {
    case delta_msg_CMD_ARM: return Request::kArm;
    case delta_msg_CMD_DISARM: return Request::kDisarm;
    case delta_msg_CMD_TAKEOFF: return Request::kTakeoff;
    case delta_msg_CMD_LAND: return Request::kLand;
    case delta_msg_CMD_FORCE_LAND: return Request::kForceLand;
    case delta_msg_CMD_HALT: return Request::kHalt;
    default: return Request::kNone;
  }
}

// Thresholds a few times the twin's (and a typical MEMS IMU's) noise plus bias.
bool ImuAtRest(const msg::ImuSample& m) {
  const Eigen::Vector3d acc(m.acc_mps2[0], m.acc_mps2[1], m.acc_mps2[2]), gyro(m.gyro_radps[0], m.gyro_radps[1], m.gyro_radps[2]);
  return m.acc_valid && m.gyro_valid && std::abs(acc.norm() - 9.80665) < 0.4 && gyro.norm() < 0.05;
}

}  // namespace

void ModeSupervisorComponent::Declare(runtime::Declarations& d) {
  state_ = &d.Input<msg::RobotState>("state", msg::topic::kRobotState, msg::QosClass::kStream, {.required = false, .max_age = 500ms});
  imu_ = &d.Input<msg::ImuSample>("imu", msg::topic::kImu, msg::QosClass::kStream, {.required = false, .max_age = 100ms});
  flight_ = &d.Input<msg::ActuatorCommand>("flight", msg::topic::kFlightCommand, msg::QosClass::kStream, {.required = false, .max_age = 100ms});
  request_ = &d.Input<msg::ModeCommand>("request", msg::topic::kModeCommand, msg::QosClass::kRequest, {.required = false, .queue = 8});
  board_ = &d.Output<msg::ActuatorCommand>("board", msg::topic::kBoardCommand, msg::QosClass::kCommand);
  setpoint_ = &d.Output<msg::PoseSetpoint>("setpoint", msg::topic::kSetpoint, msg::QosClass::kCommand);
  mode_ = &d.Output<msg::ModeState>("mode", msg::topic::kModeState, msg::QosClass::kLatched);
  takeoff_height_m_ = d.Parameter<double>("takeoff_height_m", 0.8, {.unit = "m", .min = 0.1, .max = 5.0, .description = "takeoff height above the start"});
  d.Step("supervise", [this](const runtime::TickContext& c) { return Tick(c); }, {.period = 10ms});
}

void ModeSupervisorComponent::Configure() {
  SupervisorParams p;
  p.takeoff_height_m = takeoff_height_m_();
  sm_ = std::make_unique<FlightStateMachine>(p);
}

runtime::StepStatus ModeSupervisorComponent::Tick(const runtime::TickContext& ctx) {
  SupervisorInputs in;
  if (state_->valid(ctx.now)) {
    const auto& s = state_->value();
    in.estimator_healthy = s.valid && s.health == delta_msg_EST_OK;
    in.estimator_reason = s.health_reason;
    in.p_W = Eigen::Vector3d(s.p_WC_m[0], s.p_WC_m[1], s.p_WC_m[2]);
    in.v_W = Eigen::Vector3d(s.v_WC_mps[0], s.v_WC_mps[1], s.v_WC_mps[2]);
  } else {
    in.estimator_reason = state_->has_value() ? "robot state stale" : "no robot state";
  }
  in.allocator_alive = flight_->valid(ctx.now) && flight_->value().solver_ok;
  in.imu_at_rest = imu_->valid(ctx.now) && ImuAtRest(imu_->value());
  const double t = ctx.now.seconds();
  bool handled = false;
  for (const auto& r : request_->received()) {
    std::string error;
    last_request_id_ = r.request_id;
    last_accepted_ = sm_->Update(t, in, FromCommand(r.kind), &error);
    last_error_ = error;
    if (ctx.log && !last_accepted_) ctx.log->warn("request {} refused: {}", r.request_id, error);
    handled = true;
  }
  if (!handled) sm_->Update(t, in, Request::kNone, nullptr);
  const auto fs = sm_->state();
  const bool flying = fs == delta_msg_FS_TAKEOFF || fs == delta_msg_FS_HOVER || fs == delta_msg_FS_LAND;
  // The board command: idle-armed on the ground, the allocator's numbers in flight, nothing while
  // force landing (the stale stream makes the bridge send FORCE_LANDING), disarmed otherwise.
  if (fs != delta_msg_FS_FORCE_LANDING) {
    msg::ActuatorCommand c{};
    if (flying && flight_->has_value()) c = flight_->value();
    c.rotor_count = c.rotor_count ? c.rotor_count : 3;
    c.armed = sm_->motors_armed();
    c.allocator = flying ? delta_msg_ALLOC_FLIGHT : delta_msg_ALLOC_SUPERVISOR_SAFE;
    if (!flying) {
      for (auto& th : c.thrust_N) th = 0.0;
    }
    c.header.sample_stamp_ns = flying ? c.header.sample_stamp_ns : ctx.now.ns;
    board_->Publish(c);
  }
  if (flying) {
    msg::PoseSetpoint sp{};
    sp.header.sample_stamp_ns = ctx.now.ns;
    sp.position_valid = true;
    for (int k = 0; k < 3; ++k) sp.p_WC_m[k] = sm_->target()[k];
    sp.yaw_valid = true;
    setpoint_->Publish(sp);
  }
  msg::ModeState m{};
  m.header.sample_stamp_ns = ctx.now.ns;
  m.flight_state = fs;
  m.ground_mode = delta_msg_GM_FLYING;
  m.motion_mode = delta_msg_MM_LOCOMOTION;
  m.active_allocator = flying ? delta_msg_ALLOC_FLIGHT : delta_msg_ALLOC_NONE;
  std::snprintf(m.last_transition_reason, sizeof m.last_transition_reason, "%s", sm_->reason().c_str());
  m.last_request_id = last_request_id_;
  m.last_request_accepted = last_accepted_;
  std::snprintf(m.last_request_error, sizeof m.last_request_error, "%s", last_error_.c_str());
  mode_->Publish(m);
  return runtime::StepStatus::Ok(std::string(msg::EnumName(fs)) + ": " + sm_->reason());
}

}  // namespace delta::supervisor
