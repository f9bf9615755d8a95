// Rolling scenarios in lockstep (bringup/sim_ground.yaml or sim_ground_container.yaml), as the paper's rolling
// experiments: stand up, then `roll PITCH_RATE [YAW_RATE]` with no position feedback.
//   roll_straight: 0.65 rad/s about the wheel axis (0.26 m/s on the 0.405 m frames) for 10 s.
//   roll_circle:   the same with the yaw rate of a CCW circle of 0.75 m radius, one lap.
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Geometry>

#include "scenario/flight_mission.hpp"
#include "scenario/ground_mission.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

namespace {

constexpr double kArcRadius = 0.405;
constexpr double kPitchRate = 0.65;
constexpr double kSettle = 1.0;  // s of rolling before measuring: the wheel accelerates

// Stands, rolls at (pitch_rate, yaw_rate) for `seconds`, calling `each(t, state)` while measuring.
template <class Each>
bool StandAndRoll(ScenarioSession& s, FlightRecorder& rec, RollingMeter& meter, double pitch_rate, double yaw_rate,
                  double seconds, std::string* why, Each each) {
  if (!ArmAndStand(s, rec, why)) return false;
  if (!s.Request(delta_msg_CMD_ROLL, {pitch_rate, yaw_rate}, why)) return false;
  const double t0 = s.Since();
  bool standing = true;
  s.RunFor(seconds, [&](double t) {
    rec.Record(t - t0 >= kSettle);
    rec.Pump(t);
    const auto& st = s.robot_state();
    if (t - t0 >= kSettle) {
      meter.Add(t, st);
      each(t - t0, st);
    }
    standing = s.mode().ground_mode == delta_msg_GM_ROLLING;
    return standing;
  });
  rec.Record(false);
  if (!standing) *why = std::string("left ROLLING: ") + s.mode().last_transition_reason;
  return standing;
}

// Completion fields, then the run's common metrics, plot and metrics.json.
ScenarioResult Finish(GroundRun& g, bool ok, const std::string& why) {
  auto& r = g.result;
  r.metrics.Set("scenario", r.name);
  r.metrics.Set("completed", ok);
  if (!ok) r.metrics.Set("failure", why);
  g.Finish();
  r.failure = r.passed ? std::string() : why;
  return r;
}

}  // namespace

ScenarioResult RunRollStraight(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  GroundRun g(dds, out, "roll_straight", opt);
  ScenarioSession& s = g.session;
  FlightRecorder& rec = g.recorder;
  ScenarioResult& r = g.result;
  RollingMeter meter;
  std::vector<Eigen::Vector2d> path;
  std::string why;
  const bool ok = StandAndRoll(s, rec, meter, kPitchRate, 0.0, 11.0, &why, [&](double, const msg::RobotState& st) {
    path.emplace_back(st.p_WC_m[0], st.p_WC_m[1]);
  });
  // Straightness without position feedback: the largest distance of the path from its chord.
  double off_line = 0.0;
  if (path.size() > 1 && (path.back() - path.front()).norm() > 1e-6) {
    const Eigen::Vector2d d = (path.back() - path.front()).normalized();
    for (const auto& p : path)
      off_line = std::max(off_line, std::abs(d.x() * (p - path.front()).y() - d.y() * (p - path.front()).x()));
  }
  r.metrics.Set("off_line_max_m", off_line);
  RollingMetrics(meter, kArcRadius, rec.Stats(), r.metrics);
  r.metrics.Set("pitch_rate_radps", kPitchRate);
  r.metrics.Set("commanded_speed_mps", kPitchRate * kArcRadius);
  const double speed = meter.speed_mps(), err = rec.Stats().att_rms.x();
  r.passed = ok && speed >= 0.25 && err <= 0.1;
  if (ok && !r.passed)
    why = "targets missed: speed " + std::to_string(speed) + " m/s (>= 0.25), roll error rms " + std::to_string(err) +
          " rad (<= 0.1)";
  char b[240];
  std::snprintf(
      b, sizeof b,
      "roll_straight: %s, speed %.3f m/s (paper 0.25), roll error rms %.3f rad (paper ~0.1), %.0f J/m, slip %.3f",
      ok ? "completed" : "FAILED", speed, err, r.metrics.Number("energy_per_m_J"), r.metrics.Number("slip_ratio"));
  r.summary = b;
  return Finish(g, ok, why);
}

ScenarioResult RunRollCircle(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  constexpr double kRadius = 0.75;
  GroundRun g(dds, out, "roll_circle", opt);
  ScenarioSession& s = g.session;
  FlightRecorder& rec = g.recorder;
  ScenarioResult& r = g.result;
  RollingMeter meter;
  const double speed_cmd = kPitchRate * kArcRadius, yaw_rate = speed_cmd / kRadius;
  const double lap_s = 2.0 * M_PI / yaw_rate;
  // The reference circle: through the first measured point, tangent to the wheel's heading there
  // (horizontal, across the axle; the sign from the first motion), centre on its left (CCW).
  Eigen::Vector2d p0 = Eigen::Vector2d::Constant(NAN), heading = Eigen::Vector2d::Zero(),
                  centre = Eigen::Vector2d::Constant(NAN);
  std::vector<Eigen::Vector2d> path;
  std::string why;
  const bool ok =
      StandAndRoll(s, rec, meter, kPitchRate, yaw_rate, kSettle + lap_s, &why, [&](double, const msg::RobotState& st) {
        const Eigen::Vector2d p(st.p_WC_m[0], st.p_WC_m[1]);
        if (std::isnan(p0.x())) {
          p0 = p;
          const Eigen::Vector3d axle = Eigen::Quaterniond(st.q_WB[0], st.q_WB[1], st.q_WB[2], st.q_WB[3]).normalized() *
                                       Eigen::Vector3d::UnitZ();
          heading = Eigen::Vector2d(-axle.y(), axle.x()).normalized();
        }
        if (std::isnan(centre.x()) && (p - p0).norm() > 0.05) {
          if (heading.dot(p - p0) < 0) heading = -heading;
          centre = p0 + kRadius * Eigen::Vector2d(-heading.y(), heading.x());
        }
        path.push_back(p);
      });
  double path_err_max = NAN;
  if (!std::isnan(centre.x())) {
    path_err_max = 0.0;
    for (const auto& p : path) path_err_max = std::max(path_err_max, std::abs((p - centre).norm() - kRadius));
  }
  RollingMetrics(meter, kArcRadius, rec.Stats(), r.metrics);
  r.metrics.Set("path_err_max_m", path_err_max);
  r.metrics.Set("yaw_rate_radps", yaw_rate);
  r.metrics.Set("radius_m", kRadius);
  r.passed = ok && path_err_max <= 0.2;
  if (ok && !r.passed) why = "target missed: path error max " + std::to_string(path_err_max) + " m (<= 0.2)";
  char b[240];
  std::snprintf(b, sizeof b,
                "roll_circle: %s, path error max %.3f m (paper <= 0.2), roll error max %.3f rad (paper <= 0.4), %.0f W "
                "(paper ~284), %.0f J/m (paper 1428)",
                ok ? "completed" : "FAILED", path_err_max, r.metrics.Number("roll_err_max_rad"),
                r.metrics.Number("mean_power_W"), r.metrics.Number("energy_per_m_J"));
  r.summary = b;
  return Finish(g, ok, why);
}

}  // namespace delta::tools
