// Ground manipulation in lockstep (bringup/sim_manipulation.yaml): stand up, bring an end link
// onto the ground, switch to MANIPULATION, and move the end effector with the whole-body IK.
//   ee_reach: a target 10 cm forward and 10 cm up of where the end effector is, held 3 s.
// Measured end effector: from the estimated CoG, baselink attitude and joints (model
// kinematics), in the contact plane of the IK (origin: the contact at the entry, x the heading).
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "delta/model/kinematics.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/ground_mission.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

// Where the free end of link `ee` is in the world, from the robot state.
Eigen::Vector3d EndEffectorW(const model::RobotDescription& d, model::Kinematics& k, const msg::RobotState& st,
                             int ee) {
  Eigen::VectorXd q(d.joint_count());
  for (int j = 0; j < d.joint_count(); ++j) q[j] = st.joint_angle_rad[j];
  model::ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(d.link_count()));
  const Eigen::Vector3d tip = ee == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(d.links[ee].length_m, 0, 0);
  const Eigen::Matrix3d R_WB =
      Eigen::Quaterniond(st.q_WB[0], st.q_WB[1], st.q_WB[2], st.q_WB[3]).normalized().toRotationMatrix();
  return Eigen::Vector3d(st.p_WC_m[0], st.p_WC_m[1], st.p_WC_m[2]) + R_WB * (k.X_BL[ee] * tip - k.p_BCo_B);
}

// The contact plane at the entry into manipulation.
struct Plane {
  Eigen::Vector3d origin_W;
  double yaw = 0.0;
  Eigen::Vector3d ToPlane(const Eigen::Vector3d& p_W) const {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return R.transpose() * (p_W - origin_W);
  }
};

// Rolls slowly until an end link carries the robot (the IK reaches with the other end link),
// then stops; false with the reason.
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

}  // namespace

ScenarioResult RunEeReach(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  GroundRun g(
      dds, out, "ee_reach", opt, {}, "",
      SourceDir() + (opt.container ? "/bringup/sim_manipulation_container.yaml" : "/bringup/sim_manipulation.yaml"));
  ScenarioSession& s = g.session;
  auto& m = g.result.metrics;
  const model::RobotDescription d = model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml");
  model::Kinematics k(d);
  std::string why;
  bool ok = ArmAndStand(s, g.recorder, &why) && OntoAnEndLink(s, g.recorder, &why) &&
            s.Request(delta_msg_CMD_MANIPULATION, {}, &why);
  Plane plane;
  int ee = -1;
  double t_start = 0.0, t_done = -1.0, err_sq = 0.0, min_tilt = M_PI;
  int n = 0;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  if (ok) {
    const auto& st = s.robot_state();
    plane.origin_W = Eigen::Vector3d(st.p_WContact_m[0], st.p_WContact_m[1], st.p_WContact_m[2]);
    plane.yaw = model::StandingPitchYaw(
                    Eigen::Quaterniond(st.q_WB[0], st.q_WB[1], st.q_WB[2], st.q_WB[3]).normalized().toRotationMatrix())
                    .y();
    ee = st.contact_link == 0 ? d.link_count() - 1 : 0;
    m.Set("contact_link", static_cast<double>(st.contact_link + 1));
    s.RunFor(0.5, [&](double t) {
      g.recorder.Pump(t);
      return !s.ik_status().active;
    });
    goal = plane.ToPlane(EndEffectorW(d, k, st, ee)) + Eigen::Vector3d(0.10, 0.0, 0.10);
    goal.y() = 0.0;
    msg::EndEffectorTarget target{};
    target.target_id = 1;
    target.kind = delta_msg_EE_POSITION;
    target.frame = delta_msg_EE_FRAME_CONTACT;
    for (int i = 0; i < 3; ++i) target.p_m[i] = goal[i];
    s.SendEeTarget(target);
    t_start = s.Since();
    g.recorder.Record(true);
    s.RunFor(25.0, [&](double t) {
      g.recorder.Pump(t);
      const auto& now = s.robot_state();
      const Eigen::Vector3d e = plane.ToPlane(EndEffectorW(d, k, now, ee)) - goal;
      min_tilt = std::min(min_tilt, PlaneTilt(now));
      if (t_done < 0 && e.norm() < 0.01) t_done = t;
      if (t_done >= 0) err_sq += e.squaredNorm(), ++n;
      return s.mode().ground_mode == delta_msg_GM_ROLLING && (t_done < 0 || t - t_done < 3.0);
    });
    g.recorder.Record(false);
    const auto& ik = s.ik_status();
    if (!ik.target_accepted)
      why = std::string("target refused: ") + ik.reason;
    else if (t_done < 0)
      why = "end effector not within 1 cm of the target within 25 s (" + std::string(ik.reason) + ")";
    else if (s.mode().ground_mode != delta_msg_GM_ROLLING)
      why = "left the ground mode: " + std::string(s.mode().last_transition_reason);
    ok = why.empty();
  }
  m.Set("scenario", g.result.name);
  m.Set("completed", ok);
  if (!ok) m.Set("failure", why);
  m.Set("time_to_complete_s", t_done >= 0 ? t_done - t_start : NAN);
  m.Set("ee_err_rms_m", n > 0 ? std::sqrt(err_sq / n) : NAN);
  m.Set("min_plane_tilt_rad", min_tilt);
  m.Set("stayed_standing", min_tilt > M_PI / 2 - 0.2);
  g.result.passed = ok && min_tilt > M_PI / 2 - 0.2;
  char b[256];
  std::snprintf(b, sizeof b,
                "ee_reach: %s; reached in %.1f s, rms error %.4f m over the 3 s hold, plane tilt >= %.3f rad",
                ok ? "completed" : "not completed", t_done >= 0 ? t_done - t_start : NAN,
                n > 0 ? std::sqrt(err_sq / n) : NAN, min_tilt);
  g.result.summary = b;
  g.Finish();
  g.result.failure = g.result.passed ? std::string() : (why.empty() ? "fell over" : why);
  return g.result;
}

}  // namespace delta::tools
