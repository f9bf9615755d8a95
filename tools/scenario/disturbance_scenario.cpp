// disturbance (lockstep, bringup/sim_ground.yaml or sim_ground_container.yaml): standing vertically, two torque
// impulses on the baselink, about the CoG frame's roll axis (tipping the wheel sideways) at t = 14 s and about its
// pitch axis (the wheel axis) at t = 18 s of simulated time, 4 N m for 0.1 s each (0.4 N m s, a
// firm push by hand). Metrics: recovered (standing within 0.05 rad of the vertical again 3 s after
// the last push), max_roll_err_rad / max_pitch_err_rad (CoG frame), mean_power_W at rest and
// while disturbed (the paper: about 100 W at rest, 300 W under a large disturbance).
#include <cmath>
#include <cstdio>

#include "scenario/flight_mission.hpp"
#include "scenario/ground_mission.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

namespace {

constexpr double kRollPushAt = 14.0, kPitchPushAt = 18.0, kPush = 4.0, kPushFor = 0.1, kRecover = 3.0;

std::string Push(double t, const Eigen::Vector3d& torque) {
  char b[120];
  // Link 2 is the baselink (config/robot_delta.yaml); the twin applies it in world axes.
  std::snprintf(b, sizeof b, "\"--disturbance\", \"2,%g,%g,0,0,0,%g,%g,%g\"", t, kPushFor, torque.x(), torque.y(),
                torque.z());
  return b;
}

}  // namespace

ScenarioResult RunDisturbance(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  // The robot stands up facing yaw 0 (it lies so in the twin): CoG x and y are the world's.
  GroundRun g(dds, out, "disturbance", opt,
              {{"\"--seconds\", \"600\"", "\"--seconds\", \"600\", " + Push(kRollPushAt, {kPush, 0, 0}) + ", " +
                                              Push(kPitchPushAt, {0, kPush, 0})}});
  ScenarioSession& s = g.session;
  FlightRecorder& rec = g.recorder;
  ScenarioResult& r = g.result;
  std::string why;
  bool ok = ArmAndStand(s, rec, &why);
  if (ok && s.Since() > kRollPushAt - 2.0)
    ok = false, why = "stood up too late for the scheduled pushes (" + std::to_string(s.Since()) + " s)";
  double rest_power = NAN, rest_s = 0.0;
  bool standing = ok;
  double final_err = NAN;
  if (ok) {
    rec.Record(true);
    s.RunFor(kRollPushAt - s.Since(), [&](double t) {
      rec.Pump(t);
      return true;
    });
    rest_power = rec.Stats().mean_power_W;
    rest_s = rec.Stats().recorded_s;
    s.RunFor(kPitchPushAt + kRecover - s.Since(), [&](double t) {
      rec.Pump(t);
      standing = s.mode().ground_mode == delta_msg_GM_STANDING;
      return standing;
    });
    rec.Record(false);
    final_err = std::abs(PlaneTilt(s.robot_state()) - M_PI / 2);
    if (!standing) why = std::string("left STANDING: ") + s.mode().last_transition_reason;
  }
  const TrackingStats t = rec.Stats();
  const double disturbed_s = t.recorded_s - rest_s;
  const double disturbed_power =
      disturbed_s > 0 ? (t.mean_power_W * t.recorded_s - rest_power * rest_s) / disturbed_s : NAN;
  const bool recovered = ok && standing && final_err < 0.05;
  auto& m = r.metrics;
  m.Set("scenario", "disturbance");
  m.Set("recovered", recovered);
  if (!why.empty()) m.Set("failure", why);
  m.Set("push_torque_Nm", kPush);
  m.Set("push_duration_s", kPushFor);
  m.Set("max_roll_err_rad", t.att_max.x());
  m.Set("max_pitch_err_rad", t.att_max.y());
  m.Set("final_tilt_err_rad", final_err);
  m.Set("mean_power_rest_W", rest_power);
  m.Set("mean_power_W", disturbed_power);
  m.Set("max_thrust_N", t.max_thrust_N);
  g.Finish();
  r.passed = recovered;
  r.failure = recovered ? ""
                        : (why.empty() ? "not back within 0.05 rad of the vertical " + std::to_string(kRecover) +
                                             " s after the last push"
                                       : why);
  char b[240];
  std::snprintf(b, sizeof b,
                "disturbance: %s, max roll error %.3f rad, max pitch error %.3f rad, %.0f W at rest (paper ~100), %.0f "
                "W disturbed (paper ~300)",
                recovered ? "recovered" : "NOT recovered", t.att_max.x(), t.att_max.y(), rest_power, disturbed_power);
  r.summary = b;
  return r;
}

}  // namespace delta::tools
