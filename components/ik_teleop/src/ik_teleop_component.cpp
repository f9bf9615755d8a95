#include "delta/ik_teleop/ik_teleop_component.hpp"

#include <chrono>
#include <cstdio>

#include <Eigen/Geometry>

#include "delta/runtime/error.hpp"

namespace delta::ik_teleop {

using namespace std::chrono_literals;

namespace {

Eigen::Vector3d V3(const double* v) { return {v[0], v[1], v[2]}; }
void Put(const Eigen::Vector3d& v, double* out) { out[0] = v.x(), out[1] = v.y(), out[2] = v.z(); }

}  // namespace

void IkTeleopComponent::Declare(runtime::Declarations& d) {
  state_ = &d.Input<msg::RobotState>("state", msg::topic::kRobotState, {.required = false, .max_age = 200ms});
  mode_ = &d.Input<msg::ModeState>("mode", msg::topic::kModeState, {.required = false});
  reference_ = &d.Input<msg::PoseSetpoint>("setpoint", msg::topic::kSetpoint, {.required = false, .max_age = 200ms});
  teleop_ = &d.Input<msg::TeleopCommand>("teleop", msg::topic::kTeleop, {.required = false, .max_age = 500ms});
  target_ =
      &d.Input<msg::EndEffectorTarget>("ee_target", msg::topic::kEndEffectorTarget, {.required = false, .queue = 8});
  manipulation_ = &d.Output<msg::ManipulationSetpoint>("manipulation", msg::topic::kManipulationSetpoint);
  status_ = &d.Output<msg::IkStatus>("status", msg::topic::kIkStatus);
  robot_ =
      d.Parameter<std::string>("robot_description", DELTA_DEFAULT_ROBOT, {.description = "robot description YAML"});
  const auto speed = [](const char* what) {
    return runtime::ParamOptions<double>{.unit = "m/s", .min = 0.001, .max = 1.0, .description = what};
  };
  ee_speed_ = d.Parameter<double>("ee_speed_mps", 0.05, speed("approach speed of a position target"));
  teleop_speed_ = d.Parameter<double>("teleop.speed_mps", 0.05, speed("end-effector speed at full stick"));
  teleop_yaw_rate_ = d.Parameter<double>(
      "teleop.yaw_rate_radps", 0.3, {.unit = "rad/s", .min = 0.0, .max = 1.0, .description = "yaw rate at full stick"});
  max_yaw_lead_ = d.Parameter<double>(
      "teleop.max_yaw_lead_rad", 0.3,
      {.unit = "rad", .min = 0.05, .max = 1.0, .description = "ground: the heading reference's lead on the robot's"});
  joint_rate_ = d.Parameter<double>("joint_rate_radps", 0.1755,
                                    {.unit = "rad/s", .min = 0.01, .max = 5.0, .description = "joint servo speed"});
  pitch_rate_ = d.Parameter<double>("pitch_rate_radps", 0.3,
                                    {.unit = "rad/s", .min = 0.01, .max = 1.0, .description = "baselink pitch rate"});
  velocity_timeout_ = d.Parameter<double>(
      "velocity_timeout_s", 0.5, {.unit = "s", .min = 0.05, .max = 5.0, .description = "a velocity target's life"});
  plane_tolerance_ = d.Parameter<double>(
      "plane_tolerance_m", 0.02, {.unit = "m", .min = 0.0, .max = 0.2, .description = "world targets off the plane"});
  ik_tolerance_ = d.Parameter<double>("ik.tolerance_m", 1e-4,
                                      {.unit = "m", .min = 1e-6, .max = 0.01, .description = "IK convergence"});
  joint_lower_ = d.Parameter("ik.joint_lower_rad", std::vector<double>{0.0, 0.0},
                             {.unit = "rad", .min = -3.15, .max = 3.15, .description = "joint range of the IK"});
  joint_upper_ = d.Parameter("ik.joint_upper_rad", std::vector<double>{2.0943951, 2.0943951},
                             {.unit = "rad", .min = -3.15, .max = 3.15, .description = "joint range of the IK"});
  ee_point_ = d.Parameter<std::string>(
      "ik.ee_point", "guard_end",
      {.description = "the end effector: free_end (of the end link) or guard_end (the far end of its guard arc)"});
  flight_ee_link_ = d.Parameter<int64_t>(
      "flight.ee_link", 3, {.min = 1, .max = 8, .description = "link whose free end is the end effector"});
  d.Step("plan", [this](const runtime::TickContext& c) { return Tick(c); }, {.period = 10ms});
}

void IkTeleopComponent::Configure() {
  desc_ = std::make_unique<model::RobotDescription>(model::LoadRobotDescription(robot_()));
  const int n = desc_->joint_count();
  if (static_cast<int>(joint_lower_().size()) != n || static_cast<int>(joint_upper_().size()) != n)
    throw runtime::ConfigError("ik_teleop: ik.joint_lower_rad and ik.joint_upper_rad need " + std::to_string(n) +
                               " values (the robot's joints)");
  if (flight_ee_link_() != 1 && flight_ee_link_() != desc_->link_count())
    throw runtime::ConfigError("ik_teleop: flight.ee_link must be an end link (1 or " +
                               std::to_string(desc_->link_count()) + ")");
  if (ee_point_() != "free_end" && ee_point_() != "guard_end")
    throw runtime::ConfigError("ik_teleop: ik.ee_point '" + ee_point_() + "' is not one of free_end, guard_end");
  ik::PlannerConfig c;
  c.ik.ee_point = ee_point_() == "free_end" ? ik::EePoint::kFreeEnd : ik::EePoint::kGuardEnd;
  c.ee_speed_mps = ee_speed_();
  c.teleop_speed_mps = teleop_speed_();
  c.yaw_rate_radps = teleop_yaw_rate_();
  c.max_yaw_lead_rad = max_yaw_lead_();
  c.joint_rate_radps = joint_rate_();
  c.pitch_rate_radps = pitch_rate_();
  c.velocity_timeout_s = velocity_timeout_();
  c.plane_tolerance_m = plane_tolerance_();
  c.flight_ee_link = static_cast<int>(flight_ee_link_()) - 1;
  c.ik.tolerance_m = ik_tolerance_();
  c.ik.q_lower = Eigen::Map<const Eigen::VectorXd>(joint_lower_().data(), n);
  c.ik.q_upper = Eigen::Map<const Eigen::VectorXd>(joint_upper_().data(), n);
  try {
    planner_ = std::make_unique<ik::ManipulationPlanner>(*desc_, c);
  } catch (const std::invalid_argument& e) {
    throw runtime::ConfigError(std::string("ik_teleop: ") + e.what());
  }
}

ik::RobotView IkTeleopComponent::View(runtime::Time now) const {
  ik::RobotView v;
  if (!state_->valid(now) || !mode_->has_value()) return v;
  const msg::RobotState& s = state_->value();
  const msg::ModeState& m = mode_->value();
  v.valid = s.valid;
  v.q = Eigen::VectorXd(s.joint_count);
  for (int j = 0; j < s.joint_count; ++j) v.q[j] = s.joint_angle_rad[j];
  const Eigen::Matrix3d R_WB =
      Eigen::Quaterniond(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]).normalized().toRotationMatrix();
  const Eigen::Vector2d pitch_yaw = model::StandingPitchYaw(R_WB);
  // Starting from the supervisor's baselink reference keeps the first setpoint where the
  // supervisor already is (the measured attitude lags it by the tracking error).
  const bool reference = reference_->valid(now) && reference_->value().baselink_rpy_valid;
  v.baselink_pitch_rad = reference ? reference_->value().rpy_WB_rad[1] : pitch_yaw.x();
  v.measured_pitch_rad = pitch_yaw.x();
  v.measured_yaw_rad = pitch_yaw.y();
  v.yaw_rad = reference ? reference_->value().rpy_WB_rad[2] : pitch_yaw.y();
  if (m.flight_state == delta_msg_FS_HOVER) v.yaw_rad = 2.0 * std::atan2(s.q_WC[3], s.q_WC[0]);  // CoG frame yaw
  v.contact_valid = s.contact_valid;
  v.contact_link = s.contact_link;
  v.contact_W = V3(s.p_WContact_m);
  v.p_WC = V3(s.p_WC_m);
  v.manipulation = m.motion_mode == delta_msg_MM_MANIPULATION;
  v.standing = m.flight_state == delta_msg_FS_ARM_ON &&
               (m.ground_mode == delta_msg_GM_STANDING || m.ground_mode == delta_msg_GM_ROLLING);
  v.hovering = m.flight_state == delta_msg_FS_HOVER && m.ground_mode == delta_msg_GM_FLYING;
  return v;
}

runtime::StepStatus IkTeleopComponent::Tick(const runtime::TickContext& ctx) {
  bool changed = false;
  for (const auto& t : target_->received()) {
    ik::EeRequest r;
    r.id = t.target_id;
    r.velocity = t.kind == delta_msg_EE_VELOCITY;
    r.world_frame = t.frame == delta_msg_EE_FRAME_WORLD;
    r.p = V3(t.p_m);
    r.v = V3(t.v_mps);
    if (t.yaw_valid) r.yaw_rad = t.yaw_rad;
    planner_->Request(r);
    changed = true;
  }
  ik::TeleopView tv;
  if (teleop_->valid(ctx.now)) {
    const auto& tc = teleop_->value();
    tv.fresh = true;
    tv.deadman = tc.deadman;
    tv.linear = V3(tc.linear);
    tv.yaw = tc.angular[2];
    // Normalised sticks: outside [-1, 1] is a broken client, taken as released (and said).
    if (!tv.linear.allFinite() || tv.linear.cwiseAbs().maxCoeff() > 1.0 || !std::isfinite(tv.yaw) ||
        std::abs(tv.yaw) > 1.0)
      tv.deadman = false;
  }
  const auto sp = planner_->Step(ctx.now, View(ctx.now), tv);
  if (sp) {
    msg::ManipulationSetpoint m{};
    m.header.sample_stamp_ns = ctx.now.ns;
    m.domain = sp->domain == ik::Domain::kGround ? delta_msg_MD_GROUND : delta_msg_MD_FLIGHT;
    m.joint_count = static_cast<uint8_t>(sp->q.size());
    for (Eigen::Index j = 0; j < sp->q.size(); ++j) m.joint_target_rad[j] = sp->q[j];
    m.baselink_pitch_rad = sp->baselink_pitch_rad;
    m.pitch_rate_radps = sp->pitch_rate_radps;
    m.yaw_rad = sp->yaw_rad;
    m.yaw_rate_radps = sp->yaw_rate_radps;
    Put(sp->p_WC, m.p_WC_m);
    manipulation_->Publish(m);
  }
  PublishStatus(ctx.now, changed);
  return runtime::StepStatus::Ok(planner_->status().reason);
}

void IkTeleopComponent::PublishStatus(runtime::Time now, bool changed) {
  const ik::PlannerStatus& s = planner_->status();
  changed = changed || s.reason != last_reason_;
  // Latched: on every change, and at 10 Hz for a live view.
  if (!changed && ++ticks_since_status_ < 10) return;
  ticks_since_status_ = 0;
  last_reason_ = s.reason;
  msg::IkStatus m{};
  m.header.sample_stamp_ns = now.ns;
  m.target_id = s.target_id;
  m.active = s.active;
  m.target_accepted = s.accepted;
  std::snprintf(m.reason, sizeof m.reason, "%s", s.reason.c_str());
  m.frame = s.world_frame ? delta_msg_EE_FRAME_WORLD : delta_msg_EE_FRAME_CONTACT;
  Put(s.goal, m.ee_goal_m);
  Put(s.command, m.ee_command_m);
  m.residual_m = s.residual_m;
  m.iterations = static_cast<uint16_t>(s.iterations);
  status_->Publish(m);
}

}  // namespace delta::ik_teleop
