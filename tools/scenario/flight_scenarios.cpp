// The paper's flight experiments in the SIL twin, driven through the supervisor as a user would.
//   hover:            arm, take off to 0.8 m, hover 20 s, land.
//   circle:           CCW circle of radius 0.75 m in 25 s per lap (the paper's experiment took 25 s
//                     for 2 pi 0.75 m), position, velocity and acceleration streamed on
//                     delta/trajectory; the angular rate ramps up over 3 s, one lap is measured.
//   aerial_transform: while hovering, joints [2pi/3, 2pi/3] -> [0, 2pi/3] -> [pi/2, pi/2] (back to
//                     the standard shape before landing), at the servos' rate limit.
#include <cmath>
#include <cstdio>

#include "scenario/flight_mission.hpp"
#include "scenario/flight_run.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

namespace {

std::string Vec(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "[%.4f, %.4f, %.4f]", v.x(), v.y(), v.z());
  return b;
}

}  // namespace

ScenarioResult RunHover(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  FlightRun run(dds, out, "hover", opt, 90);
  std::string why;
  Eigen::Vector3d from;
  double yaw = 0;
  if (!TakeOff(run.session, run.recorder, &from, &yaw, &why)) return run.Finish(out, why);
  run.recorder.Record(true);
  Hold(run.session, run.recorder, 20.0);
  run.recorder.Record(false);
  const bool landed = Land(run.session, run.recorder, &why);
  const TrackingStats t = run.recorder.Stats();
  auto& m = run.result.metrics;
  FlightMetrics("hover", landed, t, m);
  m.Set("max_thrust_N", t.max_thrust_run_N);
  m.Set("hover_seconds", t.recorded_s);
  run.result.passed = landed;
  run.result.summary = "hover: landed " + std::string(landed ? "true" : "false") + ", pos_rms_m " + Vec(t.pos_rms) +
                       ", att_rms_rad " + Vec(t.att_rms);
  return run.Finish(out, landed ? "" : why);
}

ScenarioResult RunCircle(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  constexpr double kRadius = 0.75, kLapS = 25.0, kRampS = 3.0;
  constexpr double kOmega = 2.0 * M_PI / kLapS;
  FlightRun run(dds, out, "circle", opt, 120);
  std::string why;
  Eigen::Vector3d from;
  double yaw = 0;
  if (!TakeOff(run.session, run.recorder, &from, &yaw, &why)) return run.Finish(out, why);
  const Eigen::Vector3d hover = from + Eigen::Vector3d(0, 0, 0.8);
  Hold(run.session, run.recorder, 3.0);
  // Centre such that the circle starts where the robot hovers.
  const Eigen::Vector3d centre = hover - Eigen::Vector3d(kRadius, 0, 0);
  const double t_start = run.session.Since();
  auto angle = [&](double tau, double* rate, double* acc) {
    if (tau < kRampS) {
      *rate = kOmega * tau / kRampS;
      *acc = kOmega / kRampS;
      return 0.5 * kOmega * tau * tau / kRampS;
    }
    *rate = kOmega;
    *acc = 0.0;
    return 0.5 * kOmega * kRampS + kOmega * (tau - kRampS);
  };
  run.session.RunFor(kRampS + kLapS, [&](double t) {
    const double tau = t - t_start;
    double rate = 0, acc = 0;
    const double th = angle(tau, &rate, &acc);
    const Eigen::Vector3d radial(std::cos(th), std::sin(th), 0), tangent(-std::sin(th), std::cos(th), 0);
    msg::PoseSetpoint sp{};
    sp.position_valid = true;
    const Eigen::Vector3d p = centre + kRadius * radial, v = kRadius * rate * tangent,
                          a = kRadius * acc * tangent - kRadius * rate * rate * radial;
    for (int k = 0; k < 3; ++k) {
      sp.p_WC_m[k] = p[k];
      sp.v_WC_mps[k] = v[k];
      sp.a_WC_mps2[k] = a[k];
    }
    sp.yaw_valid = true;
    sp.yaw_rad = yaw;
    run.session.StreamTrajectory(sp);
    run.recorder.SetReference({p, yaw});
    run.recorder.Record(tau >= kRampS);
    run.recorder.Pump(t);
    return true;
  });
  run.recorder.Record(false);
  const TrackingStats t = run.recorder.Stats();
  Hold(run.session, run.recorder, 2.0);  // the supervisor holds where the stream stopped
  const bool landed = Land(run.session, run.recorder, &why);
  auto& m = run.result.metrics;
  FlightMetrics("circle", landed, t, m);
  m.Set("max_thrust_N", t.max_thrust_N);
  const double distance = kRadius * kOmega * t.recorded_s;
  m.Set("lap_seconds", t.recorded_s);
  m.Set("distance_m", distance);
  m.Set("energy_per_m_J", t.mean_power_W * t.recorded_s / distance);
  run.result.passed = landed && t.samples > 0;
  run.result.summary = "circle: pos_rms_m " + Vec(t.pos_rms) + " (paper [0.0466, 0.0478, 0.0209]), att_rms_rad " +
                       Vec(t.att_rms) + " (paper [0.0154, 0.00057, 0.0411])";
  return run.Finish(out, landed ? "" : why);
}

ScenarioResult RunAerialTransform(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const std::vector<std::vector<double>> shapes = {{0.0, 2.0 * M_PI / 3.0}, {M_PI / 2.0, M_PI / 2.0}};
  const std::vector<double> standard = {2.0 * M_PI / 3.0, 2.0 * M_PI / 3.0};
  FlightRun run(dds, out, "aerial_transform", opt, 150);
  std::string why;
  Eigen::Vector3d from;
  double yaw = 0;
  if (!TakeOff(run.session, run.recorder, &from, &yaw, &why)) return run.Finish(out, why);
  Hold(run.session, run.recorder, 3.0);
  run.recorder.Record(true);
  bool reached = true;
  for (const auto& q : shapes) {
    if (!run.session.Request(delta_msg_CMD_JOINTS, q, &why)) return run.Finish(out, why);
    reached = WaitJoints(run.session, run.recorder, q, 25.0) && reached;
    Hold(run.session, run.recorder, 3.0);
  }
  run.recorder.Record(false);
  const TrackingStats t = run.recorder.Stats();
  if (!run.session.Request(delta_msg_CMD_JOINTS, standard, &why)) return run.Finish(out, why);
  const bool restored = WaitJoints(run.session, run.recorder, standard, 25.0);
  const bool landed = Land(run.session, run.recorder, &why);
  auto& m = run.result.metrics;
  FlightMetrics("aerial_transform", landed, t, m);
  m.Set("shapes_reached", reached && restored);
  m.Set("max_thrust_N", t.max_thrust_N);
  m.Set("thrust_margin_frac", 1.0 - t.max_thrust_N / kMaxThrustN);
  m.Set("transform_seconds", t.recorded_s);
  run.result.passed = landed && reached && restored;
  run.result.summary = "aerial_transform: pos_rms_m " + Vec(t.pos_rms) +
                       " (paper [0.00971, 0.0171, 0.0179]), max thrust " + std::to_string(t.max_thrust_N) +
                       " N of 26.5 N (paper ~23 N)";
  return run.Finish(out, landed ? (reached && restored ? "" : "a shape was not reached within 25 s") : why);
}

}  // namespace delta::tools
