// The paper's prop experiments driven by a recorded PS4 stream as its operator drove them, open
// loop as a recording is, through the teleop client's decoding and mapping (PadPlayer) in
// simulated time (bringup/sim_manipulation.yaml):
// - joystick_button (config/scenes/button_push.yaml, tests/data/joystick/ps4_kernel_button.txt):
//   arm, stand, roll towards the wall onto an end link, manipulation, the end effector up to the
//   button's height and forward, pressed, backed off, locomotion.
// - joystick_door (config/scenes/door_open.yaml, tests/data/joystick/ps4_kernel_door.txt): the
//   same approach to beside the door's handle, then the right stick turns the whole robot so
//   that the end link pushes the handle (the paper's door), let go, a counter-turn, backed off,
//   locomotion; the
//   push is logged as door_open logs it (door_push.csv, door_push.png: DoorPushLog).
// --stream FILE plays another recording. Pass: every request of the stream accepted, the prop
// worked (pressed; the door at its stop), standing throughout, the friction inside the cone,
// ending in LOCOMOTION.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "scenario/door_push_log.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/manipulation_mission.hpp"
#include "scenario/pad_player.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kTailS = 3.0;  // watched after the stream's last record

// One prop experiment by recorded stream: what differs between them.
struct JoystickProp {
  const char* scenario;                                         // run name
  const char* scene;                                            // config/scenes/
  const char* stream;                                           // tests/data/joystick/
  const char* prop;                                             // the scene's prop
  std::vector<std::pair<std::string, std::string>> edits = {};  // of the bringup copy
  const char* worked_metric;                                    // true once the prop worked
  const char* travel_metric;                                    // its largest travel, m
  std::string (*not_worked)(const PropLog&);                    // the failure when it did not
  std::string (*outcome)(const PropLog&);                       // the summary's figures
  bool log_push = false;                                        // the door's push log (DoorPushLog)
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
  std::optional<DoorPushLog> push;
  if (jp.log_push) push.emplace(g.out + "/door_push.csv");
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
    const msg::PropSample* now = FindProp(s.props(), jp.prop);
    // A recording does not say when its operator pushes: the push is the end link on the handle
    // while the door has not reached its stop.
    if (push && adopted && now)
      push->Add(s.Since() - t0, mm, mm.EndEffectorW(), *now, now->robot_force_N > 0.0 && !now->active);
    return !player.dropped();
  });
  if (push) {
    push->SetMetrics(g.result.metrics);
    push->Flush();
    g.result.metrics.Set("push_plotted", PlotScenario(g.out, "door_push"));
  }
  int refused = 0;
  r.why = player.Problem(adopted, &r.requests, &refused);
  r.ok = r.why.empty();
  g.result.metrics.Set("requests", r.requests);
  g.result.metrics.Set("requests_refused", static_cast<double>(refused));
  return r;
}

ScenarioResult RunJoystickProp(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt,
                               const JoystickProp& jp) {
  const ScenarioOptions o = WithScene(opt, jp.scene);
  GroundRun g(dds, out, jp.scenario, o, jp.edits, "", ManipulationBringup(o));
  ManipulationMission mm(g);
  StreamRun r = PlayAtProp(g, mm, jp, o);
  g.recorder.Record(false);
  const bool worked = !std::isnan(r.prop.first_active_s);
  if (r.ok && !worked) r.ok = false, r.why = jp.not_worked(r.prop);
  if (r.ok && g.session.mode().motion_mode != delta_msg_MM_LOCOMOTION)
    r.ok = false, r.why = "the run did not end in LOCOMOTION";
  const ManipulationOutcome outcome = SetManipulationOutcome(g, mm, r.prop, r.ok, r.why);
  g.result.passed = r.ok && outcome.standing && outcome.in_cone;
  auto& m = g.result.metrics;
  m.Set(jp.worked_metric, worked);
  m.Set(jp.travel_metric, r.prop.max_travel_m);
  m.Set("time_to_complete_s", r.prop.first_active_s);
  char tilt[48];
  std::snprintf(tilt, sizeof tilt, ", plane tilt >= %.3f rad; ", mm.min_tilt_rad());
  g.result.summary = std::string(jp.scenario) + ": " + (r.ok ? "completed" : "not completed") + "; " +
                     jp.outcome(r.prop) + tilt + r.requests;
  g.Finish();
  g.result.failure = g.result.passed ? std::string() : (r.why.empty() ? "tilt or friction out of bounds" : r.why);
  return g.result;
}

}  // namespace

ScenarioResult RunJoystickButton(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const JoystickProp jp{.scenario = "joystick_button",
                        .scene = "button_push.yaml",
                        .stream = "ps4_kernel_button.txt",
                        .prop = "button",
                        .worked_metric = "pressed",
                        .travel_metric = "max_travel_m",
                        .not_worked =
                            [](const PropLog& p) {
                              char b[160];
                              std::snprintf(b, sizeof b, "button not pressed (pushed in %.1f mm at most, %.1f N)",
                                            1e3 * p.max_travel_m, p.max_force_N);
                              return std::string(b);
                            },
                        .outcome =
                            [](const PropLog& p) {
                              char b[160];
                              std::snprintf(b, sizeof b, "pressed %.1f mm in (at %.1f s), force <= %.1f N",
                                            1e3 * p.max_travel_m, p.first_active_s, p.max_force_N);
                              return std::string(b);
                            }};
  return RunJoystickProp(dds, out, opt, jp);
}

ScenarioResult RunJoystickDoor(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const JoystickProp jp{.scenario = "joystick_door",
                        .scene = "door_open.yaml",
                        .stream = "ps4_kernel_door.txt",
                        .prop = "door",
                        // The push needs the yaw and roll integrals in MANIPULATION, as door_open.
                        .edits = {{"ground_allocator.gains.manipulation.attitude.i:=[0.1,0.0,0.0]",
                                   "ground_allocator.gains.manipulation.attitude.i:=[6.0,0.0,6.0]"}},
                        .worked_metric = "door_open",
                        .travel_metric = "door_travel_m",
                        .not_worked =
                            [](const PropLog& p) {
                              char b[160];
                              std::snprintf(b, sizeof b, "door not open (moved %.3f m at most, %.1f N on the handle)",
                                            p.max_travel_m, p.max_force_N);
                              return std::string(b);
                            },
                        .outcome =
                            [](const PropLog& p) {
                              char b[160];
                              std::snprintf(b, sizeof b, "open %.2f m (at %.1f s), handle force <= %.1f N",
                                            p.max_travel_m, p.first_active_s, p.max_force_N);
                              return std::string(b);
                            },
                        .log_push = true};
  return RunJoystickProp(dds, out, opt, jp);
}

}  // namespace delta::tools
