// Ground scenarios in lockstep (bringup/sim_ground.yaml: the flight stack plus the ground allocator;
// sim_ground_container.yaml with --container).
//   stand_up: lying on the ground in the standard shape, armed, `stand`: the baselink roll follows
//             the stand-up profile 0 -> pi/2 in 5 s (min-jerk, or linear with --profile linear).
#include <cmath>
#include <cstdio>
#include <fstream>

#include "delta/control/stand_up_profile.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/ground_mission.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

namespace {

using Trace = std::vector<std::pair<double, double>>;  // (t since stand, roll)

// For each target angle on the way up, how much later the robot reached it; the largest.
double MaxDelay(const Trace& trace, const control::StandUpProfile& profile, double roll0, double duration) {
  double max_delay = 0;
  for (const auto& [tau, roll] : trace) {
    if (tau < 0 || tau > duration) continue;
    const double target = profile.At(tau).angle;
    if (target < roll0 + 0.05 || target > M_PI / 2 - 0.05) continue;
    double reached = NAN;
    for (const auto& [tau2, roll2] : trace) {
      if (tau2 >= tau && roll2 >= target) {
        reached = tau2;
        break;
      }
    }
    max_delay = std::max(max_delay, std::isnan(reached) ? INFINITY : reached - tau);
  }
  return max_delay;
}

// After the profile's end, when the roll last came within 0.05 rad of the vertical for good.
double SettleTime(const Trace& trace, double duration) {
  double settle = NAN;
  for (size_t i = trace.size(); i-- > 0;) {
    if (std::abs(trace[i].second - M_PI / 2) > 0.05) {
      // Rounded to the sample clock: a settle within the profile reads 0, not -1e-16.
      settle = i + 1 < trace.size() ? std::max(0.0, std::round((trace[i + 1].first - duration) * 1e6) * 1e-6) : NAN;
      break;
    }
    if (i == 0) settle = 0.0;
  }
  return settle;
}

}  // namespace

ScenarioResult RunStandUp(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  constexpr double kDuration = 5.0, kAfter = 6.0;
  GroundRun g(dds, out, "stand_up", opt, {}, "stand_up_recorder");
  ScenarioSession& s = g.session;
  FlightRecorder& rec = g.recorder;
  ScenarioResult& r = g.result;
  std::ofstream csv(out + "/stand_up.csv");
  csv << "t_s,target_roll_rad,roll_rad,pitch_rad\n";
  std::string why;
  auto fail = [&](const std::string& w) {
    r.failure = w;
    r.metrics.Set("scenario", "stand_up");
    r.metrics.Set("stood", false);
    r.metrics.Set("failure", w);
    g.Finish();
    r.summary = "stand_up: FAILED: " + w;
    return r;
  };
  if (!s.WaitReady(60.0, 1.5, &why)) return fail(why);
  if (!s.Request(delta_msg_CMD_ARM, {}, &why)) return fail(why);
  if (!s.WaitMode(delta_msg_FS_ARM_ON, 5.0, [&](double t) { rec.Pump(t); })) return fail("not ARM_ON within 5 s");
  const double roll0 = s.robot_state().rpy_WB_rad[0];
  if (!s.Request(delta_msg_CMD_STAND, {}, &why)) return fail(why);
  const double t0 = s.Since();
  const control::StandUpProfile profile(
      roll0, M_PI / 2, kDuration,
      opt.linear_profile ? control::StandUpShape::kLinear : control::StandUpShape::kMinimumJerk);
  Trace trace;
  s.RunFor(kDuration + kAfter, [&](double t) {
    rec.Pump(t);
    const auto& st = s.robot_state();
    const double tau = t - t0;
    trace.emplace_back(tau, st.rpy_WB_rad[0]);
    csv << tau << "," << profile.At(tau).angle << "," << st.rpy_WB_rad[0] << "," << st.rpy_WB_rad[1] << "\n";
    // The supervisor's mode report follows the command by a tick or two.
    return tau < 0.5 || s.mode().ground_mode == delta_msg_GM_STANDING;
  });
  const double max_thrust = rec.Stats().max_thrust_run_N;
  const double max_delay = MaxDelay(trace, profile, roll0, kDuration);
  double overshoot = 0;
  for (const auto& [tau, roll] : trace) overshoot = std::max(overshoot, roll - M_PI / 2);
  const double settle = SettleTime(trace, kDuration);
  const double final_roll = trace.empty() ? NAN : trace.back().second;
  const bool stood = s.mode().ground_mode == delta_msg_GM_STANDING && std::abs(final_roll - M_PI / 2) < 0.1;
  auto& m = r.metrics;
  m.Set("scenario", "stand_up");
  m.Set("profile", opt.linear_profile ? "linear" : "min_jerk");
  m.Set("stood", stood);
  m.Set("final_roll_rad", final_roll);
  m.Set("max_delay_s", max_delay);
  m.Set("overshoot_rad", overshoot);
  m.Set("settle_s", settle);
  m.Set("max_thrust_N", max_thrust);
  m.Set("reason", std::string(s.mode().last_transition_reason));
  csv.flush();
  m.Set("profile_plotted", PlotScenario(out, "stand_up"));
  g.Finish();
  r.passed = stood;
  r.failure = stood ? ""
                    : std::string("did not stand: final roll ") + std::to_string(final_roll) + " rad (" +
                          s.mode().last_transition_reason + ")";
  char b[200];
  std::snprintf(b, sizeof b,
                "stand_up (%s): stood %s, max_delay_s %.2f (paper ~1 s min-jerk, up to 3 s linear), overshoot %.3f "
                "rad, final roll %.3f rad",
                opt.linear_profile ? "linear" : "min_jerk", stood ? "true" : "false", max_delay, overshoot, final_roll);
  r.summary = b;
  return r;
}

}  // namespace delta::tools
