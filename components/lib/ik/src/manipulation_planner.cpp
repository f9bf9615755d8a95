#include "delta/ik/manipulation_planner.hpp"

#include <cmath>
#include <cstdio>

#include "delta/core/interval.hpp"

namespace delta::ik {

namespace {

std::string Vec(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.3f, %.3f, %.3f) m", v.x(), v.y(), v.z());
  return b;
}

Eigen::Matrix3d Rz(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

Eigen::Vector3d Lift(const Eigen::Vector2d& p) { return {p.x(), 0.0, p.y()}; }

constexpr double kMaxTickS = 0.1;  // a longer interval moves nothing (reported)
constexpr double kOnTheWayM = 1e-3;

}  // namespace

ManipulationPlanner::ManipulationPlanner(const model::RobotDescription& d, PlannerConfig config)
    : desc_(d), config_(std::move(config)), chain_(d), kin_(d) {
  if (config_.flight_ee_link < 0) config_.flight_ee_link = d.link_count() - 1;
}

void ManipulationPlanner::Enter(Domain d, const RobotView& robot) {
  domain_ = d;
  pending_.reset();
  velocity_mode_ = false;
  yaw_ = robot.yaw_rad;
  yaw_rate_ = 0.0;
  yaw_goal_.reset();
  if (d == Domain::kGround) {
    const int last = desc_.link_count() - 1;
    ik_ = std::make_unique<GroundIk>(chain_, robot.contact_link, last - robot.contact_link, config_.ik);
    // The servos overshoot their targets a little: the IK starts from the nearest state in its range.
    state_ = ik_->WithinBounds(ik_->FromBaselinkPitch(robot.baselink_pitch_rad, robot.q));
    ik_->SetAnchor(state_);
    commanded_ = state_;
    bias_ = Eigen::VectorXd::Zero(1 + state_.q.size());
    contact0_W_ = robot.contact_W;
    command_ = goal_ = Lift(ik_->EndEffector(state_));
    status_ = PlannerStatus{};
    status_.reason = "manipulating on the ground: holding the end effector where it is";
  } else {
    q_ = robot.q;
    p_WC_ = robot.p_WC;
    flight_offset_C_ = FlightEndEffectorOffset();  // the hover shape is held: computed once
    command_ = goal_ = p_WC_ + Rz(yaw_) * flight_offset_C_;
    status_ = PlannerStatus{};
    status_.world_frame = true;
    status_.reason = "manipulating in flight: holding the end effector where it is";
  }
  status_.active = true;
  status_.goal = goal_;
  status_.command = command_;
}

Eigen::Vector3d ManipulationPlanner::FlightEndEffectorOffset() {
  // Hovering, the CoG frame is level: the links lie in the horizontal plane.
  model::Kinematics& k = kin_;
  model::ComputeKinematics(desc_, k, q_, Eigen::VectorXd::Zero(desc_.link_count()));
  const int e = config_.flight_ee_link;
  const Eigen::Vector2d p_L = chain_.EePointL(e, config_.ik.ee_point);
  const Eigen::Vector3d tip(p_L.x(), p_L.y(), 0.0);
  return k.R_CL[static_cast<size_t>(e)] * tip + k.p_CL_C[static_cast<size_t>(e)];
}

Eigen::Vector3d ManipulationPlanner::ToPlane(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d rel = p_W - contact0_W_;
  return {rel.dot(Rz(yaw_).col(0)), rel.dot(Rz(yaw_).col(1)), rel.z()};
}

void ManipulationPlanner::Refuse(const EeRequest& r, const std::string& why) {
  status_.target_id = r.id;
  status_.accepted = false;
  status_.reason = "target refused: " + why;
}

void ManipulationPlanner::Accept(const EeRequest& r) {
  if (!r.p.allFinite() || !r.v.allFinite() || (r.yaw_rad && !std::isfinite(*r.yaw_rad))) return Refuse(r, "not finite");
  const bool ground = domain_ == Domain::kGround;
  if (ground && r.yaw_rad) return Refuse(r, "a yaw goes with flight targets; on the ground the sticks turn the robot");
  if (!ground && !r.world_frame) return Refuse(r, "in flight targets are in the world frame");
  Eigen::Vector3d p = ground && r.world_frame ? ToPlane(r.p) : r.p;
  Eigen::Vector3d v = ground && r.world_frame ? Rz(yaw_).transpose() * r.v : r.v;
  if (r.velocity) {
    if (v.norm() > config_.ee_speed_mps + 1e-9) {
      char b[128];
      std::snprintf(b, sizeof b, "velocity %.3f m/s above the end-effector speed %.3f m/s", v.norm(),
                    config_.ee_speed_mps);
      return Refuse(r, b);
    }
    if (ground && std::abs(v.y()) > 1e-6) return Refuse(r, "a velocity out of the links' plane; turn (yaw) instead");
    velocity_ = ground ? Eigen::Vector3d(v.x(), 0, v.z()) : v;
    velocity_mode_ = true;
    velocity_until_ = last_ + core::FromSeconds(config_.velocity_timeout_s);
    status_.reason = "moving the end effector at " + Vec(velocity_) + "/s";
  } else {
    if (ground && std::abs(p.y()) > config_.plane_tolerance_m) {
      char b[160];
      std::snprintf(b, sizeof b, "%.3f m out of the links' plane (tolerance %.3f m); turn the robot (yaw) first", p.y(),
                    config_.plane_tolerance_m);
      return Refuse(r, b);
    }
    if (ground) {
      const GroundIkResult check = ik_->Solve(state_, Eigen::Vector2d(p.x(), p.z()));
      if (!check.ok) return Refuse(r, check.reason);
      p.y() = 0.0;
    }
    goal_ = p;
    velocity_mode_ = false;
    if (r.yaw_rad) yaw_goal_ = *r.yaw_rad;
    status_.reason = "going to " + Vec(goal_) + " at " + std::to_string(config_.ee_speed_mps).substr(0, 5) + " m/s";
  }
  status_.target_id = r.id;
  status_.accepted = true;
}

Eigen::Vector3d ManipulationPlanner::Motion(core::Time now, double dt, const TeleopView& teleop) {
  yaw_rate_ = 0.0;
  if (teleop.fresh && teleop.deadman) {
    // The sticks move the end effector; a target in progress is dropped where it is.
    velocity_mode_ = false;
    yaw_rate_ = teleop.yaw * config_.yaw_rate_radps;
    const Eigen::Vector3d v =
        domain_ == Domain::kGround ? Eigen::Vector3d(teleop.linear.x(), 0, teleop.linear.z()) : teleop.linear;
    goal_ = command_ + v * config_.teleop_speed_mps * dt;
    return goal_ - command_;
  }
  if (velocity_mode_) {
    if (now < velocity_until_) return velocity_ * dt;
    velocity_mode_ = false;
    goal_ = command_;
    status_.reason = "velocity target ended (no new one for " +
                     std::to_string(config_.velocity_timeout_s).substr(0, 4) + " s): holding";
  }
  const Eigen::Vector3d d = goal_ - command_;
  const double step = std::min(d.norm(), config_.ee_speed_mps * dt);
  return d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized() * step) : Eigen::Vector3d::Zero();
}

void ManipulationPlanner::UpdateBias(double dt, const RobotView& robot) {
  if (config_.bias_time_constant_s <= 0.0 || !std::isfinite(robot.measured_pitch_rad) || dt <= 0.0) return;
  const GroundIkState m = ik_->FromBaselinkPitch(robot.measured_pitch_rad, robot.q);
  Eigen::VectorXd off(bias_.size());
  off << std::remainder(m.psi_rad - commanded_.psi_rad, 2 * M_PI), m.q - commanded_.q;
  bias_ += (off - bias_) * std::min(1.0, dt / config_.bias_time_constant_s);
  if (bias_.cwiseAbs().maxCoeff() > config_.max_bias_rad) {
    bias_ *= config_.max_bias_rad / bias_.cwiseAbs().maxCoeff();
    status_.reason = "the robot settles far from its commands: offset compensation limited to " +
                     std::to_string(config_.max_bias_rad).substr(0, 4) + " rad";
  }
}

std::optional<PlannerSetpoint> ManipulationPlanner::GroundStep(core::Time now, double dt, const TeleopView& teleop,
                                                               const RobotView& robot) {
  UpdateBias(dt, robot);
  const Eigen::Vector3d next = command_ + Motion(now, dt, teleop);
  const double pitch_before = ik_->BaselinkPitch(commanded_);
  if ((next - command_).norm() > 0.0) {
    // One descent from where the robot is: continuity, no jump to another branch of the IK.
    const GroundIkResult r = ik_->Descend(state_, Eigen::Vector2d(next.x(), next.z()));
    status_.iterations = r.iterations;
    // Within a millimetre of this tick's point is on the way (the command follows the pose
    // reached, the goal stays): the descent may stop short of its 0.1 mm against an active margin.
    if (r.ok || (r.residual_m < kOnTheWayM && ik_->CheckState(r.state).empty())) {
      // The joints and the baselink at their rates: the step is scaled as a whole.
      Eigen::VectorXd step(1 + r.state.q.size());
      step << r.state.psi_rad - state_.psi_rad, r.state.q - state_.q;
      const double scale =
          std::max({1.0, std::abs(step[0]) / (config_.pitch_rate_radps * dt),
                    step.tail(step.size() - 1).cwiseAbs().maxCoeff() / (config_.joint_rate_radps * dt)});
      state_.psi_rad += step[0] / scale;
      state_.q += step.tail(step.size() - 1) / scale;
      command_ = Lift(ik_->EndEffector(state_));
    } else {
      goal_ = command_;  // at the edge: the target stops where the robot can go
      status_.reason = "holding at the edge of the workspace: " + r.reason;
    }
    status_.residual_m = (Lift(ik_->EndEffector(state_)) - next).norm();
  }
  yaw_ += yaw_rate_ * dt;
  if (std::isfinite(robot.measured_yaw_rad)) {
    // Only the stick winds the reference away from a blocked robot; a robot that has swung past
    // a held reference (a door breaking away) is brought back to it, not followed.
    const double lead = std::remainder(yaw_ - robot.measured_yaw_rad, 2 * M_PI);
    if (std::abs(lead) > config_.max_yaw_lead_rad && lead * yaw_rate_ > 0.0) {
      yaw_ = robot.measured_yaw_rad + std::copysign(config_.max_yaw_lead_rad, lead);
      yaw_rate_ = 0.0;
      status_.reason = "the heading reference held " + std::to_string(config_.max_yaw_lead_rad).substr(0, 4) +
                       " rad ahead of the robot's (it is pushing against something)";
    }
  }
  PlannerSetpoint s;
  s.domain = Domain::kGround;
  // The command is where the IK has the robot less the offset it settles at; the joints stay in
  // the IK's range (the compensation stops at its ends).
  Eigen::VectorXd lo, hi;
  ik_->Bounds(lo, hi);
  commanded_.psi_rad = state_.psi_rad - bias_[0];
  commanded_.q =
      (state_.q - bias_.tail(bias_.size() - 1)).cwiseMax(lo.tail(lo.size() - 1)).cwiseMin(hi.tail(hi.size() - 1));
  s.q = commanded_.q;
  s.baselink_pitch_rad = ik_->BaselinkPitch(commanded_);
  s.pitch_rate_radps = dt > 0 ? (s.baselink_pitch_rad - pitch_before) / dt : 0.0;
  s.yaw_rad = yaw_;
  s.yaw_rate_radps = yaw_rate_;
  return s;
}

std::optional<PlannerSetpoint> ManipulationPlanner::FlightStep(core::Time now, double dt, const TeleopView& teleop) {
  command_ += Motion(now, dt, teleop);
  if (yaw_goal_ && yaw_rate_ == 0.0) {
    const double d = std::remainder(*yaw_goal_ - yaw_, 2 * M_PI);
    yaw_rate_ = std::clamp(d / std::max(dt, 1e-9), -config_.yaw_rate_radps, config_.yaw_rate_radps);
    if (std::abs(d) < 1e-9) yaw_goal_.reset();
  }
  yaw_ += yaw_rate_ * dt;
  p_WC_ = command_ - Rz(yaw_) * flight_offset_C_;
  PlannerSetpoint s;
  s.domain = Domain::kFlight;
  s.q = q_;
  s.p_WC = p_WC_;
  s.yaw_rad = yaw_;
  s.yaw_rate_radps = yaw_rate_;
  return s;
}

std::optional<PlannerSetpoint> ManipulationPlanner::Step(core::Time now, const RobotView& robot,
                                                         const TeleopView& teleop) {
  const int last = desc_.link_count() - 1;
  const bool on_end_link = robot.contact_valid && (robot.contact_link == 0 || robot.contact_link == last);
  const Domain want = !robot.valid || !robot.manipulation ? Domain::kNone
                      : robot.standing && on_end_link     ? Domain::kGround
                      : robot.hovering                    ? Domain::kFlight
                                                          : Domain::kNone;
  if (want == Domain::kNone) {
    status_.active = false;
    status_.reason = robot.manipulation ? "not manipulating: stand on an end link or hover" : "not manipulating";
    domain_ = Domain::kNone;
    if (pending_) Refuse(*pending_, "not manipulating (send manipulation, standing on an end link or hovering)");
    pending_.reset();
    last_ = now;
    return std::nullopt;
  }
  const bool entering = want != domain_;
  if (entering) Enter(want, robot);
  double dt = entering ? 0.0 : (now - last_).count() * 1e-9;
  if (const std::string bad = core::ImplausibleInterval(dt, kMaxTickS, "ik_teleop"); !bad.empty()) {
    status_.reason = bad + ": nothing moved this tick";
    dt = 0.0;
  }
  last_ = now;
  if (pending_) {
    Accept(*pending_);
    pending_.reset();
  }
  auto s = domain_ == Domain::kGround ? GroundStep(now, dt, teleop, robot) : FlightStep(now, dt, teleop);
  status_.goal = goal_;
  status_.command = command_;
  return s;
}

}  // namespace delta::ik
