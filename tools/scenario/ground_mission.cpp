#include "scenario/ground_mission.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "delta/control/allocation_frame.hpp"
#include "scenario/flight_mission.hpp"

namespace delta::tools {

SessionOptions GroundSessionOptions(const ScenarioOptions& opt) {
  SessionOptions so{opt.seed, 900.0, TwinEnvironment(opt), true, opt.container, "", true};
  so.record_file = opt.record_file;
  so.replacements = {{"mode_supervisor.stand.profile:=min_jerk",
                      std::string("mode_supervisor.stand.profile:=") + (opt.linear_profile ? "linear" : "min_jerk")}};
  return so;
}

namespace {

SessionOptions WithEdits(SessionOptions so, const std::vector<std::pair<std::string, std::string>>& edits,
                         const std::string& lockstep_bringup) {
  so.replacements.insert(so.replacements.end(), edits.begin(), edits.end());
  so.lockstep_bringup = lockstep_bringup;
  return so;
}

}  // namespace

GroundRun::GroundRun(const runtime::DdsConfig& dds, const std::string& out_dir, const std::string& name,
                     const ScenarioOptions& opt, const std::vector<std::pair<std::string, std::string>>& edits,
                     const std::string& csv, const std::string& lockstep_bringup)
    : dir(out_dir),
      out(out_dir),
      csv_name(csv.empty() ? name : csv),
      session(dds, WithEdits(GroundSessionOptions(opt), edits, lockstep_bringup)),
      recorder(session, out_dir + "/" + csv_name + ".csv") {
  result.name = name;
}

void GroundRun::Finish() {
  session.Request(delta_msg_CMD_HALT, {}, nullptr);
  CommonMetrics(session, recorder, result.metrics);
  recorder.FlushCsv();
  result.metrics.Set("plotted", PlotScenario(out, csv_name));
  result.metrics.WriteJson(out + "/metrics.json");
}

double PlaneTilt(const msg::RobotState& st) {
  return control::PlaneTilt(
      Eigen::Quaterniond(st.q_WB[0], st.q_WB[1], st.q_WB[2], st.q_WB[3]).normalized().toRotationMatrix());
}

bool ArmAndStand(ScenarioSession& s, FlightRecorder& rec, std::string* why) {
  if (!s.WaitReady(60.0, 1.5, why)) return false;
  if (!s.Request(delta_msg_CMD_ARM, {}, why)) return false;
  if (!s.WaitMode(delta_msg_FS_ARM_ON, 5.0, [&](double t) { rec.Pump(t); })) {
    *why = "not ARM_ON within 5 s";
    return false;
  }
  if (!s.Request(delta_msg_CMD_STAND, {}, why)) return false;
  const double t0 = s.Since();
  bool ok = true;
  s.RunFor(6.0, [&](double t) {
    rec.Pump(t);
    ok = t - t0 < 0.5 || s.mode().ground_mode == delta_msg_GM_STANDING;
    return ok;
  });
  const double tilt = PlaneTilt(s.robot_state());
  if (!ok || std::abs(tilt - M_PI / 2) > 0.2) {
    *why = std::string("did not stand up (link plane at ") + std::to_string(tilt) + " rad; " +
           s.mode().last_transition_reason + ")";
    return false;
  }
  return true;
}

void RollingMeter::Add(double t, const msg::RobotState& st) {
  const Eigen::Vector2d p(st.p_WC_m[0], st.p_WC_m[1]);
  if (started_) {
    const double dt = t - t_last_;
    distance_ += (p - last_).norm();
    rolled_ += std::abs(st.w_WC_C_radps[1]) * dt;
  } else {
    t_first_ = t;
    started_ = true;
  }
  t_last_ = t;
  last_ = p;
}

void RollingMetrics(const RollingMeter& m, double arc_radius_m, const TrackingStats& t, Metrics& out) {
  out.Set("distance_m", m.distance_m());
  out.Set("speed_mps", m.speed_mps());
  out.Set("roll_err_rms_rad", t.att_rms.x());
  out.Set("roll_err_max_rad", t.att_max.x());
  out.Set("mean_power_W", t.mean_power_W);
  out.Set("energy_per_m_J", m.distance_m() > 0 ? t.mean_power_W * m.seconds() / m.distance_m() : NAN);
  // Slip: path length against the arc the wheel turned through (0 = rolling without slip).
  const double arc = m.rolled_rad() * arc_radius_m;
  out.Set("slip_ratio", arc > 0 ? 1.0 - m.distance_m() / arc : NAN);
  out.Set("max_thrust_N", t.max_thrust_N);
}

}  // namespace delta::tools
