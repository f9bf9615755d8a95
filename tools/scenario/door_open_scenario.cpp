// door_open (the paper's section V-C, bringup/sim_manipulation.yaml with the scene
// config/scenes/door_open.yaml): stand up, roll onto an end link, MANIPULATION, turn the robot so
// that the end link passes beside the door's handle, reach past the handle's axis, then, as the
// paper's operator, hold the yaw stick towards the door's opening: the end link's side pushes the
// handle, and the extension stick keeps the end effector at the handle's depth as the door slides
// (the paper: "the EE target keeps being updated as the door moves away").
// Pass: the door open by 0.5 m (its stop), standing throughout and for 4 s after, the friction
// inside the cone.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "scenario/door_push_log.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/manipulation_mission.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kBesideM = 0.045;     // the link's plane from the handle's axis (bar radius 1.5 cm + 3 cm)
constexpr double kPastAxisM = 0.025;   // the end effector past the handle's axis (the leaf is 5 cm behind)
constexpr double kPushStick = 0.6;     // of the yaw stick while pushing
constexpr double kDoorSpeedMps = 0.1;  // the operator's pace of the door
constexpr double kPushTimeoutS = 60.0;
constexpr double kAfterOpenS = 4.0;  // watched after the door is open, the sticks released

Eigen::Vector3d V3(const double* v) { return {v[0], v[1], v[2]}; }

// Why a push that ran out of time failed: how far the door came, and the supervisor's last word.
std::string DoorNotOpen(const PropLog& door, const msg::ModeState& mode) {
  char b[96];
  std::snprintf(b, sizeof b, "door not open within %.0f s (moved %.3f m, %.1f N at most; ", kPushTimeoutS,
                door.max_travel_m, door.max_force_N);
  return b + std::string(mode.last_transition_reason) + ")";
}

// The door run's metrics and summary; passed when open, standing and inside the cone.
void DoorMetrics(GroundRun& g, const ManipulationMission& mm, const PropLog& door, const DoorPushLog& push, bool& ok,
                 std::string& why, double push_s) {
  auto& m = g.result.metrics;
  const ManipulationOutcome outcome = SetManipulationOutcome(g, mm, door, ok, why);
  push.SetMetrics(m);
  m.Set("door_travel_m", door.max_travel_m);
  m.Set("door_open", !std::isnan(door.first_active_s));
  m.Set("time_to_complete_s", door.first_active_s);
  m.Set("push_time_s", push_s);
  g.result.passed = ok && outcome.standing && outcome.in_cone;
  const auto& gc = g.recorder.ground_constraints();
  char line[320];
  std::snprintf(line, sizeof line,
                "door_open: %s; open %.2f m after %.1f s of pushing, handle force <= %.1f N, yaw acceleration %.1f "
                "rad/s^2 (median; <= %.1f), pitch oscillation <= %.3f rad, friction ratio <= %.2f (mu %.2f)",
                ok ? "completed" : "not completed", door.max_travel_m, push_s, door.max_force_N,
                m.Number("push_yaw_alpha_p50_radps2"), m.Number("push_yaw_alpha_max_radps2"), mm.max_pitch_osc_rad(),
                gc.max_friction_ratio, gc.friction_mu);
  g.result.summary = line;
}

}  // namespace

ScenarioResult RunDoorOpen(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const ScenarioOptions o = WithScene(opt, "door_open.yaml");
  // The push needs the yaw and the roll integrals in MANIPULATION (ground_allocator_component.cpp
  // says why).
  GroundRun g(dds, out, "door_open", o,
              {{"ground_allocator.gains.manipulation.attitude.i:=[0.1,0.0,0.0]",
                "ground_allocator.gains.manipulation.attitude.i:=[6.0,0.0,6.0]"}},
              "", ManipulationBringup(o));
  ManipulationMission mm(g);
  ScenarioSession& s = g.session;
  PropLog door{"door"};
  DoorPushLog push_log(g.out + "/door_push.csv");
  std::string why;
  const msg::PropSample* d = mm.EnterAt("door", &why);
  bool ok = d != nullptr;
  double t_open = NAN, t_push = NAN;
  if (ok) {
    const Eigen::Vector3d h = V3(d->p_W_m), u = V3(d->axis_W),
                          n(std::cos(d->facing_yaw_rad), std::sin(d->facing_yaw_rad), 0);
    // Beside the handle on the side it is pushed from, just past its axis.
    const Eigen::Vector3d beside = h - kBesideM * u - kPastAxisM * n;
    const Eigen::Vector3d to = beside - mm.plane().origin_W;
    const double t0 = s.Since();
    auto pump = [&](double) {
      door.Add(s.TakePropSamples(), t0);
      return true;
    };
    auto log = [&](bool pushing, const Eigen::Vector3d& ee) {
      if (const msg::PropSample* now = FindProp(s.props(), "door")) push_log.Add(s.Since() - t0, mm, ee, *now, pushing);
    };
    ok = mm.TurnTo(std::atan2(to.y(), to.x()), 10.0, &why) && mm.MoveTo(beside, 0.015, 1.0, 30.0, &why, pump);
    if (ok) {
      t_push = s.Since() - t0;
      double stick = 0.0, last_sent = -1.0;
      mm.Run(kPushTimeoutS, [&](double t) {
        pump(t);
        const msg::PropSample* now = FindProp(s.props(), "door");
        const Eigen::Vector3d ee = mm.EndEffectorW();
        log(!(now && now->active), ee);
        if (now && now->active) return false;
        const auto& st = s.robot_state();
        const Eigen::Vector3d c(st.p_WContact_m[0], st.p_WContact_m[1], 0.0);
        // Turning which way moves the end effector along the door's opening.
        const double sign = Eigen::Vector3d::UnitZ().cross(ee - c).dot(u) > 0 ? 1.0 : -1.0;
        // Ramped, as a thumb, on the door's speed: pushed while it stands, let go and held back
        // once it slides faster than kDoorSpeed (the yaw integral that broke it away keeps it
        // moving; a held stick swings the robot past the handle). The paper's operator opened it
        // in stages too.
        const double want = std::clamp(kPushStick * (1.0 - now->velocity_mps / kDoorSpeedMps), 0.0, kPushStick);
        stick += std::clamp(want - stick, -0.05, 0.02);
        // The end effector kept at the depth it had past the handle's axis: the yaw swings it on
        // a circle, the door slides on a line.
        const double depth_err = (ee - V3(now->p_W_m)).dot(-n) - kPastAxisM;
        const double extend = std::clamp(-depth_err / 0.02, -1.0, 1.0);
        if (t - last_sent >= 0.019) {
          mm.Teleop(true, extend, sign * stick);
          last_sent = t;
        }
        return s.mode().ground_mode == delta_msg_GM_ROLLING;
      });
      mm.Teleop(false, 0.0, 0.0);
      t_open = door.first_active_s;
      // Let go and watch the robot after the breakaway: standing is judged over this too, and a
      // failsafe in it fails the run (ManipulationMission::lost).
      if (!std::isnan(t_open))
        mm.Run(kAfterOpenS, [&](double t) {
          log(false, mm.EndEffectorW());
          return pump(t);
        });
      if (std::isnan(t_open)) ok = false, why = DoorNotOpen(door, s.mode());
    }
  }
  g.recorder.Record(false);
  DoorMetrics(g, mm, door, push_log, ok, why, t_open - t_push);
  push_log.Flush();
  g.result.metrics.Set("push_plotted", PlotScenario(g.out, "door_push"));
  g.Finish();
  g.result.failure = g.result.passed ? std::string() : (why.empty() ? "tilt or friction out of bounds" : why);
  return g.result;
}

}  // namespace delta::tools
