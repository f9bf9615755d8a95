// The paper's prop experiments driven by a recorded PS4 stream as its operator drove them, open
// loop as a recording is, through the teleop client's decoding and mapping (PadPlayer) in
// simulated time (bringup/sim_manipulation.yaml):
// - joystick_button (config/scenes/button_push.yaml, tests/data/joystick/ps4_kernel_button.txt):
//   arm, stand, roll towards the wall onto an end link, manipulation, the end effector up to the
//   button's height and forward, pressed, backed off, locomotion.
// - joystick_door (config/scenes/door_open.yaml, tests/data/joystick/ps4_kernel_door.txt): the
//   same approach to beside the door's handle, then the right stick turns the whole robot so
//   that the end link pushes the handle (the paper's door), let go, backed off, locomotion.
// --stream FILE plays another recording. Pass: every request of the stream accepted, the prop
// worked (pressed; the door at its stop), standing throughout, the friction inside the cone,
// ending in LOCOMOTION.
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include "scenario/manipulation_mission.hpp"
#include "scenario/pad_player.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kTailS = 3.0;  // watched after the stream's last record

// One prop experiment by recorded stream: what differs between them.
struct JoystickProp {
  const char* scenario;                                    // run name
  const char* scene;                                       // config/scenes/
  const char* stream;                                      // tests/data/joystick/
  const char* prop;                                        // the scene's prop
  std::vector<std::pair<std::string, std::string>> edits;  // of the bringup copy
};

struct StreamRun {
  bool ok = false;
  std::string why, requests;
  PropLog prop;
};

// Plays the stream until its end (and kTailS), logging the prop; judged as PadPlayer says.
StreamRun PlayAtProp(GroundRun& g, ManipulationMission& mm, const JoystickProp& jp, const ScenarioOptions& o) {
  ScenarioSession& s = g.session;
  StreamRun r{.prop = PropLog{jp.prop}};
  r.ok = s.WaitReady(60.0, 1.5, &r.why);
  if (!r.ok) return r;
  const std::string stream = o.stream.empty() ? SourceDir() + "/tests/data/joystick/" + jp.stream : o.stream;
  PadPlayer player(s, stream);
  bool adopted = false;
  const double t0 = s.Since();
  mm.Run(player.end_s() - s.Since() + kTailS, [&](double t) {
    player.Tick(t);
    r.prop.Add(s.TakePropSamples(), t0);
    const auto& md = s.mode();
    if (!adopted && md.motion_mode == delta_msg_MM_MANIPULATION && s.ik_status().active) {
      mm.Adopt();  // standing and friction are judged from here
      adopted = true;
    }
    return !player.dropped();
  });
  int refused = 0;
  r.why = player.Problem(adopted, &r.requests, &refused);
  r.ok = r.why.empty();
  g.result.metrics.Set("requests", r.requests);
  g.result.metrics.Set("requests_refused", static_cast<double>(refused));
  return r;
}

// The common end: in LOCOMOTION, standing and inside the cone, the failure named.
void Judge(GroundRun& g, const ManipulationMission& mm, StreamRun& r) {
  if (r.ok && g.session.mode().motion_mode != delta_msg_MM_LOCOMOTION)
    r.ok = false, r.why = "the run did not end in LOCOMOTION";
  const ManipulationOutcome outcome = SetManipulationOutcome(g, mm, r.prop, r.ok, r.why);
  g.result.passed = r.ok && outcome.standing && outcome.in_cone;
}

void Finish(GroundRun& g, const StreamRun& r) {
  g.Finish();
  g.result.failure = g.result.passed ? std::string() : (r.why.empty() ? "tilt or friction out of bounds" : r.why);
}

}  // namespace

ScenarioResult RunJoystickButton(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const JoystickProp jp{"joystick_button", "button_push.yaml", "ps4_kernel_button.txt", "button", {}};
  const ScenarioOptions o = WithScene(opt, jp.scene);
  GroundRun g(dds, out, jp.scenario, o, jp.edits, "", ManipulationBringup(o));
  ManipulationMission mm(g);
  StreamRun r = PlayAtProp(g, mm, jp, o);
  g.recorder.Record(false);
  const PropLog& button = r.prop;
  if (r.ok && std::isnan(button.first_active_s)) {
    char b[160];
    std::snprintf(b, sizeof b, "button not pressed (pushed in %.1f mm at most, %.1f N)", 1e3 * button.max_travel_m,
                  button.max_force_N);
    r.ok = false, r.why = b;
  }
  Judge(g, mm, r);
  auto& m = g.result.metrics;
  m.Set("pressed", !std::isnan(button.first_active_s));
  m.Set("max_travel_m", button.max_travel_m);
  m.Set("time_to_complete_s", button.first_active_s);
  char b[320];
  std::snprintf(b, sizeof b,
                "joystick_button: %s; pressed %.1f mm in (at %.1f s), force <= %.1f N, plane tilt >= %.3f rad; %s",
                r.ok ? "completed" : "not completed", 1e3 * button.max_travel_m, button.first_active_s,
                button.max_force_N, mm.min_tilt_rad(), r.requests.c_str());
  g.result.summary = b;
  Finish(g, r);
  return g.result;
}

ScenarioResult RunJoystickDoor(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  // The push needs the yaw and roll integrals in MANIPULATION, as door_open.
  const JoystickProp jp{"joystick_door",
                        "door_open.yaml",
                        "ps4_kernel_door.txt",
                        "door",
                        {{"ground_allocator.gains.manipulation.attitude.i:=[0.1,0.0,0.0]",
                          "ground_allocator.gains.manipulation.attitude.i:=[6.0,0.0,6.0]"}}};
  const ScenarioOptions o = WithScene(opt, jp.scene);
  GroundRun g(dds, out, jp.scenario, o, jp.edits, "", ManipulationBringup(o));
  ManipulationMission mm(g);
  StreamRun r = PlayAtProp(g, mm, jp, o);
  g.recorder.Record(false);
  const PropLog& door = r.prop;
  if (r.ok && std::isnan(door.first_active_s)) {
    char b[160];
    std::snprintf(b, sizeof b, "door not open (moved %.3f m at most, %.1f N on the handle)", door.max_travel_m,
                  door.max_force_N);
    r.ok = false, r.why = b;
  }
  Judge(g, mm, r);
  auto& m = g.result.metrics;
  m.Set("door_open", !std::isnan(door.first_active_s));
  m.Set("door_travel_m", door.max_travel_m);
  m.Set("time_to_complete_s", door.first_active_s);
  char b[320];
  std::snprintf(b, sizeof b,
                "joystick_door: %s; open %.2f m (at %.1f s), handle force <= %.1f N, plane tilt >= %.3f rad; %s",
                r.ok ? "completed" : "not completed", door.max_travel_m, door.first_active_s, door.max_force_N,
                mm.min_tilt_rad(), r.requests.c_str());
  g.result.summary = b;
  Finish(g, r);
  return g.result;
}

}  // namespace delta::tools
