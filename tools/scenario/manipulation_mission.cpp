#include "scenario/manipulation_mission.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "delta/model/contact.hpp"
#include "delta/model/exerted_force.hpp"
#include "scenario/flight_mission.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

Eigen::Matrix3d Attitude(const msg::RobotState& st) {
  return Eigen::Quaterniond(st.q_WB[0], st.q_WB[1], st.q_WB[2], st.q_WB[3]).normalized().toRotationMatrix();
}

// The yaw rate at full stick: the IK/teleop component's teleop.yaw_rate_radps as the bringups
// leave it (TurnTo's stick is a rate, its loop is on the heading).
constexpr double kYawRateAtFullStick = 0.3;

}  // namespace

bool OntoAnEndLink(ScenarioSession& s, FlightRecorder& rec, std::string* why) {
  // Within `margin` of the middle of an end link's arc; the roll stops well inside (0.15 rad) so
  // that the wheel settling back after the stop stays within the accepted 0.4 rad.
  auto on_end = [&](double margin) {
    const auto& st = s.robot_state();
    return st.contact_valid && st.contact_link != 1 && std::abs(st.contact_arc_angle_rad - M_PI / 2) < margin;
  };
  if (!on_end(0.4)) {
    if (!s.Request(delta_msg_CMD_ROLL, {0.3, 0.0}, why)) return false;
    s.RunFor(15.0, [&](double t) {
      rec.Pump(t);
      return !on_end(0.15);
    });
    if (!s.Request(delta_msg_CMD_ROLL, {0.0, 0.0}, why)) return false;
    s.RunFor(2.0, [&](double t) {
      rec.Pump(t);
      return true;
    });
  }
  if (!on_end(0.4)) *why = "no end link came onto the ground within 15 s of rolling";
  return on_end(0.4);
}

ScenarioOptions WithScene(const ScenarioOptions& opt, const std::string& file) {
  ScenarioOptions o = opt;
  if (o.scene.empty()) o.scene = SourceDir() + "/config/scenes/" + file;
  return o;
}

std::string ManipulationBringup(const ScenarioOptions& opt) {
  return SourceDir() + (opt.container ? "/bringup/sim_manipulation_container.yaml" : "/bringup/sim_manipulation.yaml");
}

Eigen::Vector3d ContactPlane::ToPlane(const Eigen::Vector3d& p_W) const {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * (p_W - origin_W);
}

double StandingYaw(const msg::RobotState& st) { return model::StandingPitchYaw(Attitude(st)).y(); }
double StandingPitch(const msg::RobotState& st) { return model::StandingPitchYaw(Attitude(st)).x(); }

ManipulationMission::ManipulationMission(GroundRun& g, ik::EePoint point)
    : g_(g), desc_(model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml")), kin_(desc_), point_(point) {}

bool ManipulationMission::Enter(std::string* why) {
  ScenarioSession& s = g_.session;
  if (!ArmAndStand(s, g_.recorder, why) || !OntoAnEndLink(s, g_.recorder, why) ||
      !s.Request(delta_msg_CMD_MANIPULATION, {}, why))
    return false;
  Adopt();
  Run(0.5, [&](double) { return !s.ik_status().active; });
  if (!s.ik_status().active) *why = std::string("the IK did not take over: ") + s.ik_status().reason;
  return s.ik_status().active;
}

void ManipulationMission::Adopt() {
  const auto& st = g_.session.robot_state();
  plane_.origin_W = Eigen::Vector3d(st.p_WContact_m[0], st.p_WContact_m[1], st.p_WContact_m[2]);
  plane_.yaw = StandingYaw(st);
  ee_ = st.contact_link == 0 ? desc_.link_count() - 1 : 0;
  ee_point_L_ = ik::PlanarChain(desc_).EePointL(ee_, point_);
  g_.result.metrics.Set("contact_link", static_cast<double>(st.contact_link + 1));
  manipulating_ = true;
  entry_W_ = EndEffectorW();
  g_.recorder.Record(true);
}

bool ManipulationMission::MoveBackTowards(Eigen::Vector3d back, std::string* why,
                                          const std::function<bool(double)>& each) {
  // The entry point is held in the world while the wheel rolls under the reach (the IK's plane
  // keeps the contact where manipulation began), so it can end up a millimetre outside the
  // workspace (button_push seed 18). Refused as out of reach, the operator aims a centimetre
  // closer to where the end effector is, at most kBackRetries times; any other refusal stands.
  for (int attempt = 0;; ++attempt) {
    std::string w;
    if (MoveTo(back, 0.02, 1.0, 30.0, &w, each)) return true;
    if (attempt == kBackRetries || w.find("out of reach") == std::string::npos) {
      *why = w;
      return false;
    }
    back += 0.01 * (EndEffectorW() - back).normalized();
    ++back_reaims_;
  }
}

bool ManipulationMission::Leave(std::string* why, const std::function<bool(double)>& each, double up_m) {
  ScenarioSession& s = g_.session;
  const double heading = StandingYaw(s.robot_state());
  const Eigen::Vector3d back = entry_W_ + Eigen::Vector3d(0.01 * std::cos(heading), 0.01 * std::sin(heading), up_m);
  if (!MoveBackTowards(back, why, each) || !s.Request(delta_msg_CMD_LOCOMOTION, {}, why)) return false;
  manipulating_ = false;
  g_.recorder.Record(false);  // the manipulation's measurements end here
  constraints_at_leave_ = g_.recorder.ground_constraints();
  const std::vector<double> standard(desc_.standard_joint_angles_rad.data(),
                                     desc_.standard_joint_angles_rad.data() + desc_.joint_count());
  auto rolling = [&](double t) { return (!each || each(t)) && s.mode().ground_mode == delta_msg_GM_ROLLING; };
  if (!s.Request(delta_msg_CMD_JOINTS, standard, why)) return false;
  Run(4.0, rolling);
  if (s.mode().ground_mode != delta_msg_GM_ROLLING) {
    *why = "left the ground mode while the joints went back: " + std::string(s.mode().last_transition_reason);
    return false;
  }
  if (!s.Request(delta_msg_CMD_DOWN, {}, why)) return false;
  Run(8.0, [&](double t) { return (!each || each(t)) && PlaneTilt(s.robot_state()) > 0.05; });
  if (PlaneTilt(s.robot_state()) > 0.05) {
    *why = "not lying on the frames 8 s after down (plane at " + std::to_string(PlaneTilt(s.robot_state())) + " rad; " +
           s.mode().last_transition_reason + ")";
    return false;
  }
  return true;
}

const msg::PropSample* ManipulationMission::EnterAt(const std::string& name, std::string* why) {
  if (!Enter(why)) return nullptr;
  const msg::PropSample* p = FindProp(g_.session.props(), name);
  if (!p) *why = "the twin has no prop '" + name + "' (the scene must have one by that name)";
  return p;
}

Eigen::Vector3d ManipulationMission::EndEffectorW() {
  const msg::RobotState& st = g_.session.robot_state();
  Eigen::VectorXd q(desc_.joint_count());
  for (int j = 0; j < desc_.joint_count(); ++j) q[j] = st.joint_angle_rad[j];
  model::ComputeKinematics(desc_, kin_, q, Eigen::VectorXd::Zero(desc_.link_count()));
  const Eigen::Vector3d p_L(ee_point_L_.x(), ee_point_L_.y(), 0.0);
  return Eigen::Vector3d(st.p_WC_m[0], st.p_WC_m[1], st.p_WC_m[2]) +
         Attitude(st) * (kin_.X_BL[static_cast<size_t>(ee_)] * p_L - kin_.p_BCo_B);
}

Eigen::Vector3d ManipulationMission::ExertedForceW() {
  const msg::RobotState& st = g_.session.robot_state();
  const msg::ActuatorCommand& c = g_.recorder.last_command();
  const int n = desc_.link_count();
  if (ee_ < 0 || !c.armed || c.rotor_count != n) return Eigen::Vector3d::Constant(NAN);
  Eigen::VectorXd q(desc_.joint_count()), phi(n), thrust(n);
  for (int j = 0; j < desc_.joint_count(); ++j) q[j] = st.joint_angle_rad[j];
  for (int i = 0; i < n; ++i) phi[i] = st.gimbal_angle_rad[i], thrust[i] = c.thrust_N[i];
  // {C} with world axes: gravity straight down, the force in the world's axes.
  model::ComputeKinematics(desc_, kin_, q, phi, Attitude(st));
  const model::ContactPoint contact = model::ComputeContactPoint(desc_, kin_);
  if (!contact.valid) return Eigen::Vector3d::Constant(NAN);
  const auto e = static_cast<size_t>(ee_);
  const Eigen::Vector3d p_ee = kin_.R_CL[e] * Eigen::Vector3d(ee_point_L_.x(), ee_point_L_.y(), 0.0) + kin_.p_CL_C[e];
  return model::EstimateExertedForce(model::MakeRotorGeometry(desc_, kin_, contact.p_C), thrust, phi, contact.p_C, p_ee,
                                     Eigen::Vector3d(0.0, 0.0, -kin_.mass_kg * desc_.gravity_mps2))
      .force_C;
}

void ManipulationMission::Observe(double t) {
  g_.recorder.Pump(t);
  if (!manipulating_) return;
  const msg::RobotState& st = g_.session.robot_state();
  const double pitch = StandingPitch(st), dt = std::isnan(last_t_) ? 0.0 : t - last_t_;
  last_t_ = t;
  pitch_lp_ =
      std::isnan(pitch_lp_) ? pitch : pitch_lp_ + std::remainder(pitch - pitch_lp_, 2 * M_PI) * std::min(1.0, dt);
  max_pitch_osc_ = std::max(max_pitch_osc_, std::abs(std::remainder(pitch - pitch_lp_, 2 * M_PI)));
  min_tilt_ = std::min(min_tilt_, PlaneTilt(st));
  const msg::ModeState& m = g_.session.mode();
  if (lost_.empty() && m.flight_state != delta_msg_FS_ARM_ON) {
    char at[32];
    std::snprintf(at, sizeof at, "at %.1f s: ", t);
    lost_ = at + std::string(msg::EnumName(m.flight_state)) + ", " + std::string(msg::EnumName(m.motion_mode)) + ": " +
            m.last_transition_reason;
  }
}

void ManipulationMission::Run(double seconds, const std::function<bool(double)>& each) {
  g_.session.RunFor(seconds, [&](double t) {
    Observe(t);
    return !each || each(t);
  });
}

void ManipulationMission::Teleop(bool deadman, double linear_x, double yaw) {
  msg::TeleopCommand c{};
  c.deadman = deadman;
  c.linear[0] = linear_x;
  c.angular[2] = yaw;
  g_.session.SendTeleop(c);
}

bool ManipulationMission::TurnTo(double yaw, double timeout_s, std::string* why) {
  ScenarioSession& s = g_.session;
  double stick = 0.0, last_sent = -1.0;
  bool there = false;
  Run(timeout_s, [&](double t) {
    const double err = std::remainder(yaw - StandingYaw(s.robot_state()), 2 * M_PI);
    // A yaw rate of 2 rad/s per rad of error, ramped (about 1.5 rad/s^2 at most, as an operator's thumb).
    const double want = std::clamp(2.0 * err / kYawRateAtFullStick, -1.0, 1.0);
    stick += std::clamp(want - stick, -0.05, 0.05);
    there = std::abs(err) < 0.003 && std::abs(stick) < 0.05;
    if (there) return false;
    if (t - last_sent >= 0.019) {
      Teleop(true, 0.0, stick);
      last_sent = t;
    }
    return s.mode().ground_mode == delta_msg_GM_ROLLING;
  });
  Teleop(false, 0.0, 0.0);  // let go: the IK holds the end effector and the heading
  if (!there)
    *why = "did not turn to yaw " + std::to_string(yaw) + " rad within " + std::to_string(timeout_s) + " s (at " +
           std::to_string(StandingYaw(s.robot_state())) + " rad; " + s.mode().last_transition_reason + ")";
  return there;
}

Eigen::Vector3d ManipulationMission::ErrorInHeading(const Eigen::Vector3d& p_W) {
  return Eigen::AngleAxisd(-StandingYaw(g_.session.robot_state()), Eigen::Vector3d::UnitZ()) * (EndEffectorW() - p_W);
}

bool ManipulationMission::MoveTo(const Eigen::Vector3d& p_W, double tol_m, double hold_s, double timeout_s,
                                 std::string* why, const std::function<bool(double)>& each) {
  ScenarioSession& s = g_.session;
  uint32_t id = SendTarget(p_W);
  double t_reached = -1.0;
  bool refused = false, stop = false;
  const double t_end = s.Since() + timeout_s;
  double t_turned = s.Since();
  while (!stop && s.Since() < t_end) {
    bool turn = false;
    Run(t_end - s.Since(), [&](double t) {
      const auto& ik = s.ik_status();
      if (ik.target_id == id && !ik.target_accepted) return !(refused = true);
      const double e = (EndEffectorW() - p_W).norm();
      if (t_reached < 0) Steer(p_W, t);
      if (t_reached < 0 && e < tol_m) t_reached = t;
      if (t_reached >= 0) err_sq_ += e * e, ++n_err_;
      if (each && !each(t)) return !(stop = true);
      if (s.mode().ground_mode != delta_msg_GM_ROLLING || (t_reached >= 0 && t - t_reached >= hold_s))
        return !(stop = true);
      // The heading has drifted off the target (the links' motion moves the yaw a little): as
      // an operator, turn the robot back onto it, then send the target again.
      const Eigen::Vector3d off = ErrorInHeading(p_W);
      turn = t_reached < 0 && t - t_turned > 1.0 && std::abs(off.y()) > 0.008 &&
             (Eigen::Map<const Eigen::Vector3d>(ik.ee_command_m) - steer_sent_).norm() < 2e-3;
      return !turn;
    });
    if (refused || !turn) break;
    // About the contact: the turn that brings the end effector's bearing onto the target's.
    const auto& st = s.robot_state();
    const Eigen::Vector2d c(st.p_WContact_m[0], st.p_WContact_m[1]);
    const Eigen::Vector2d to_target = p_W.head<2>() - c, to_ee = EndEffectorW().head<2>() - c;
    const double turn_by =
        std::remainder(std::atan2(to_target.y(), to_target.x()) - std::atan2(to_ee.y(), to_ee.x()), 2 * M_PI);
    if (!TurnTo(StandingYaw(st) + turn_by, 10.0, why)) return false;
    t_turned = s.Since();
    id = SendTarget(p_W);
  }
  if (refused)
    *why = std::string("target refused: ") + s.ik_status().reason;
  else if (s.mode().ground_mode != delta_msg_GM_ROLLING)
    *why = "left the ground mode: " + std::string(s.mode().last_transition_reason) +
           " (the allocator's last: " + g_.recorder.ground_constraints().last_fallback + ")";
  else if (t_reached < 0 && why->empty()) {
    char b[256];
    const Eigen::Vector3d c(s.ik_status().ee_command_m[0], s.ik_status().ee_command_m[1],
                            s.ik_status().ee_command_m[2]);
    const Eigen::Vector3d e = ErrorInHeading(p_W);
    std::snprintf(b, sizeof b,
                  "end effector %.3f m from the target after %.0f s (tolerance %.3f m; off by %.3f ahead, %.3f to "
                  "the left, %.3f up; the IK's command at ",
                  e.norm(), timeout_s, tol_m, e.x(), e.y(), e.z());
    *why = b + std::to_string(c.x()).substr(0, 6) + ", " + std::to_string(c.z()).substr(0, 6) + "; " +
           s.ik_status().reason + ")";
  }
  return why->empty() && t_reached >= 0;
}

void ManipulationMission::Steer(const Eigen::Vector3d& goal_W, double t) {
  if (!(goal_W - steer_goal_).isZero(1e-9)) {  // a new goal: SendTarget has just sent it
    steer_goal_ = goal_W;
    steer_correction_.setZero();
    steer_last_t_ = t;
    return;
  }
  const auto& ik = g_.session.ik_status();
  const Eigen::Vector3d command = Eigen::Map<const Eigen::Vector3d>(ik.ee_command_m);
  if (t - steer_last_t_ < 0.5 || ik.target_id != target_id_ || (command - steer_sent_).norm() > 2e-3) return;
  steer_last_t_ = t;
  Eigen::Vector3d e = goal_W - EndEffectorW();
  if (e.norm() < 2e-3) return;
  steer_correction_ += 0.7 * e;
  if (steer_correction_.norm() > 0.05) steer_correction_ *= 0.05 / steer_correction_.norm();
  const Eigen::Vector3d goal = steer_goal_;
  SendTarget(goal + steer_correction_);
  steer_goal_ = goal;
}

uint32_t ManipulationMission::SendTarget(const Eigen::Vector3d& p_W) {
  ScenarioSession& s = g_.session;
  msg::EndEffectorTarget target{};
  target.target_id = ++target_id_;
  target.kind = delta_msg_EE_POSITION;
  target.frame = delta_msg_EE_FRAME_CONTACT;
  const Eigen::Vector3d d = p_W - plane_.origin_W;
  const double heading = StandingYaw(s.robot_state());
  target.p_m[0] = d.x() * std::cos(heading) + d.y() * std::sin(heading);
  target.p_m[2] = d.z();
  steer_sent_ = Eigen::Vector3d(target.p_m[0], 0.0, target.p_m[2]);
  steer_goal_ = Eigen::Vector3d::Constant(NAN);  // Steer takes the next goal as new
  s.SendEeTarget(target);
  return target.target_id;
}

const msg::PropSample* FindProp(const msg::PropState& s, const std::string& name) {
  for (uint8_t i = 0; i < s.prop_count && i < delta_msg_MAX_PROPS; ++i) {
    if (name == s.props[i].name) return &s.props[i];
  }
  return nullptr;
}

void PropLog::Add(const std::vector<msg::PropState>& in, double t0_s) {
  for (const auto& s : in) {
    const msg::PropSample* p = FindProp(s, name);
    if (!p) continue;
    ++samples;
    max_travel_m = std::max(max_travel_m, p->travel_m);
    max_force_N = std::max(max_force_N, p->robot_force_N);
    if (p->active && std::isnan(first_active_s)) first_active_s = s.t_s - t0_s;
  }
}

ManipulationOutcome SetManipulationOutcome(GroundRun& g, const ManipulationMission& mm, const PropLog& prop, bool& ok,
                                           std::string& why) {
  auto& m = g.result.metrics;
  if (ok && !mm.lost().empty()) ok = false, why = "disarmed while manipulating, " + mm.lost();
  const auto& gc = mm.constraints();
  ManipulationOutcome o;
  o.standing = mm.min_tilt_rad() > M_PI / 2 - 0.2;
  o.in_cone = gc.samples > 0 && gc.max_friction_ratio <= gc.friction_mu + 1e-6;
  m.Set("scenario", g.result.name);
  m.Set("completed", ok);
  if (!ok) m.Set("failure", why);
  m.Set("ee_err_rms_m", mm.ee_err_rms_m());
  m.Set("max_contact_force_N", prop.max_force_N);
  m.Set("max_pitch_osc_rad", mm.max_pitch_osc_rad());
  m.Set("min_plane_tilt_rad", mm.min_tilt_rad());
  m.Set("stayed_standing", o.standing);
  m.Set("friction_in_cone", o.in_cone);
  m.Set("manipulation_friction_ratio", gc.max_friction_ratio);  // max_friction_ratio: the whole run
  return o;
}

}  // namespace delta::tools
