// joystick_button (bringup/sim_manipulation.yaml, config/scenes/button_push.yaml): the paper's
// button push driven by a recorded PS4 stream as its operator drove it
// (tests/data/joystick/ps4_kernel_button.txt, or --stream FILE): arm, stand, roll towards the wall
// onto an end link, manipulation, the end effector up to the button's height and forward, pressed,
// backed off, locomotion. Open loop, as a recording is, through the teleop client's decoding and
// mapping (PadPlayer) in simulated time.
// Pass: every request of the stream accepted, the button pressed, standing throughout, the
// friction inside the cone, ending in LOCOMOTION.
#include <cmath>
#include <cstdio>

#include "scenario/manipulation_mission.hpp"
#include "scenario/pad_player.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kTailS = 3.0;  // watched after the stream's last record

}  // namespace

ScenarioResult RunJoystickButton(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const ScenarioOptions o = WithScene(opt, "button_push.yaml");
  GroundRun g(dds, out, "joystick_button", o, {}, "", ManipulationBringup(o));
  ManipulationMission mm(g);
  ScenarioSession& s = g.session;
  auto& m = g.result.metrics;
  std::string why;
  bool ok = s.WaitReady(60.0, 1.5, &why);
  const std::string stream = o.stream.empty() ? SourceDir() + "/tests/data/joystick/ps4_kernel_button.txt" : o.stream;
  PropLog button{"button"};
  bool adopted = false;
  std::unique_ptr<PadPlayer> player;
  if (ok) {
    player = std::make_unique<PadPlayer>(s, stream);
    const double t0 = s.Since();
    mm.Run(player->end_s() - s.Since() + kTailS, [&](double t) {
      player->Tick(t);
      button.Add(s.TakePropSamples(), t0);
      const auto& md = s.mode();
      if (!adopted && md.motion_mode == delta_msg_MM_MANIPULATION && s.ik_status().active) {
        mm.Adopt();  // standing and friction are judged from here
        adopted = true;
      }
      return !player->dropped();
    });
  }
  g.recorder.Record(false);
  int refused = 0;
  std::string requests;
  if (ok && !(why = player->Problem(adopted, &requests, &refused)).empty()) ok = false;
  if (ok && std::isnan(button.first_active_s)) {
    char b[160];
    std::snprintf(b, sizeof b, "button not pressed (pushed in %.1f mm at most, %.1f N)", 1e3 * button.max_travel_m,
                  button.max_force_N);
    ok = false, why = b;
  }
  if (ok && s.mode().motion_mode != delta_msg_MM_LOCOMOTION) ok = false, why = "the run did not end in LOCOMOTION";
  const ManipulationOutcome outcome = SetManipulationOutcome(g, mm, button, ok, why);
  m.Set("requests", requests);
  m.Set("requests_refused", static_cast<double>(refused));
  m.Set("pressed", !std::isnan(button.first_active_s));
  m.Set("max_travel_m", button.max_travel_m);
  m.Set("time_to_complete_s", button.first_active_s);
  g.result.passed = ok && outcome.standing && outcome.in_cone;
  char b[320];
  std::snprintf(b, sizeof b,
                "joystick_button: %s; pressed %.1f mm in (at %.1f s), force <= %.1f N, plane tilt >= %.3f rad; %s",
                ok ? "completed" : "not completed", 1e3 * button.max_travel_m, button.first_active_s,
                button.max_force_N, mm.min_tilt_rad(), requests.c_str());
  g.result.summary = b;
  g.Finish();
  g.result.failure = g.result.passed ? std::string() : (why.empty() ? "tilt or friction out of bounds" : why);
  return g.result;
}

}  // namespace delta::tools
