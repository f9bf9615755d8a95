// button_push (the paper's section V-C, bringup/sim_manipulation.yaml with the scene
// config/scenes/button_push.yaml): stand up, roll onto an end link, MANIPULATION, turn the robot
// until the button lies in the links' plane (yaw stick), bring the end effector 4 cm in front of
// the button, press it in past its press point, hold, and pull back; then back to the entry
// shape, LOCOMOTION, the standard joints and down onto the frames (ManipulationMission::Leave).
// Pass: pressed, the baselink pitch's oscillation within 10 deg, standing throughout, the
// friction of the commands inside the cone.
#include <cmath>
#include <cstdio>

#include "scenario/manipulation_mission.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kApproachM = 0.04;  // in front of the face
// The press target lies past the button's stop (6 mm): the end effector settles short of its
// command under the load, as an operator pushes until the button clicks.
constexpr double kPressDepthM = 0.02;
constexpr double kPressHoldS = 0.5;  // pressed this long, then back

}  // namespace

ScenarioResult RunButtonPush(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const ScenarioOptions o = WithScene(opt, "button_push.yaml");
  GroundRun g(dds, out, "button_push", o, {}, "", ManipulationBringup(o));
  ManipulationMission mm(g);
  ScenarioSession& s = g.session;
  auto& m = g.result.metrics;
  PropLog button{"button"};
  std::string why;
  const msg::PropSample* b = mm.EnterAt("button", &why);
  bool ok = b != nullptr;
  double t_pressed = NAN, press_offset = NAN;
  bool lying = false;
  if (ok) {
    const Eigen::Vector3d c_W(b->p_W_m[0], b->p_W_m[1], b->p_W_m[2]);
    const Eigen::Vector3d n(std::cos(b->facing_yaw_rad), std::sin(b->facing_yaw_rad), 0.0);
    const Eigen::Vector3d c_P = mm.plane().ToPlane(c_W);
    m.Set("button_in_plane_m", std::vector<double>{c_P.x(), c_P.y(), c_P.z()});
    const double t0 = s.Since();
    auto pump = [&](double) {
      button.Add(s.TakePropSamples(), t0);
      return true;
    };
    ok = mm.TurnTo(mm.plane().yaw + std::atan2(c_P.y(), c_P.x()), 10.0, &why) &&
         mm.MoveTo(c_W + kApproachM * n, 0.01, 1.0, 30.0, &why, pump);
    if (ok) {
      const Eigen::Vector3d press = c_W - kPressDepthM * n;
      mm.SendTarget(press);
      mm.Run(20.0, [&](double t) {
        pump(t);
        mm.Steer(press, t);
        const msg::PropSample* now = FindProp(s.props(), "button");
        if (now && now->active && std::isnan(press_offset)) {
          const Eigen::Vector3d d = mm.EndEffectorW() - c_W;
          press_offset = (d - d.dot(n) * n).norm();
        }
        return s.mode().ground_mode == delta_msg_GM_ROLLING &&
               (std::isnan(button.first_active_s) || t - t0 < button.first_active_s + kPressHoldS);
      });
      t_pressed = button.first_active_s;
      if (std::isnan(t_pressed))
        ok = false, why = "button not pressed within 20 s (pushed in " + std::to_string(1e3 * button.max_travel_m) +
                          " mm at most, " + std::to_string(button.max_force_N) + " N; " + s.ik_status().reason + ")";
    }
    ok = ok && mm.MoveTo(c_W + kApproachM * n, 0.01, 1.0, 20.0, &why, pump);
    if (ok && FindProp(s.props(), "button")->active) ok = false, why = "the button stayed pressed after the retreat";
    lying = ok && mm.Leave(&why, pump);
    ok = ok && lying;
  }
  g.recorder.Record(false);
  const ManipulationOutcome outcome = SetManipulationOutcome(g, mm, button, ok, why);
  m.Set("pressed", !std::isnan(t_pressed));
  m.Set("max_travel_m", button.max_travel_m);
  m.Set("press_offset_m", press_offset);
  m.Set("time_to_complete_s", t_pressed);
  m.Set("lying_at_end", lying);
  m.Set("leave_reaims", static_cast<double>(mm.leave_reaims()));
  g.result.passed = ok && outcome.standing && outcome.in_cone && mm.max_pitch_osc_rad() <= 10.0 * M_PI / 180;
  const auto& gc = mm.constraints();
  char line[320];
  std::snprintf(line, sizeof line,
                "button_push: %s; pressed %.1f s after the start of the reach (%.1f mm in, %.1f mm off centre), "
                "force <= %.1f N, pitch oscillation <= %.3f rad, friction ratio <= %.2f (mu %.2f)",
                ok ? "completed" : "not completed", t_pressed, 1e3 * button.max_travel_m, 1e3 * press_offset,
                button.max_force_N, mm.max_pitch_osc_rad(), gc.max_friction_ratio, gc.friction_mu);
  g.result.summary = line;
  g.Finish();
  g.result.failure =
      g.result.passed ? std::string() : (why.empty() ? "pitch oscillation, tilt or friction out of bounds" : why);
  return g.result;
}

}  // namespace delta::tools
