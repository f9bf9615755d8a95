// joystick_reach (bringup/sim_manipulation.yaml): a recorded PS4 stream drives the stack from
// lying to standing to an end-effector move, as an operator with a pad would
// (tests/data/joystick/ps4_kernel_reach.txt, or --stream FILE): OPTIONS arms, L1 + d-pad up
// stands, L1 + the left stick rolls onto an end link, R2 switches to manipulation, R1 + the left
// stick moves the end effector forward, R1 + the right stick up. The stream goes through the
// teleop client's own decoding, layout choice and mapping (teleop::RecordedPad) in simulated
// time, its chords as the client's requests: the same seed gives the same run.
// Pass: every request of the stream accepted, the end effector moved forward and up by at least
// 70 % of what the sticks asked (the IK/teleop speed times the time held), standing throughout.
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "scenario/manipulation_mission.hpp"
#include "scenario/pad_player.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kAskedM = 0.10;  // 2 s of full stick at the IK/teleop's 0.05 m/s, per direction
constexpr double kTailS = 3.0;    // watched after the stream's last record

}  // namespace

ScenarioResult RunJoystickReach(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  GroundRun g(dds, out, "joystick_reach", opt, {}, "", ManipulationBringup(opt));
  ManipulationMission mm(g);
  ScenarioSession& s = g.session;
  auto& m = g.result.metrics;
  std::string why;
  bool ok = s.WaitReady(60.0, 1.5, &why);
  const std::string stream =
      opt.stream.empty() ? SourceDir() + "/tests/data/joystick/ps4_kernel_reach.txt" : opt.stream;
  double min_tilt = M_PI, stood_at = NAN;
  bool adopted = false;
  Eigen::Vector3d ee0 = Eigen::Vector3d::Zero(), moved = Eigen::Vector3d::Zero();
  double yaw0 = 0.0;
  std::unique_ptr<PadPlayer> player;
  if (ok) {
    player = std::make_unique<PadPlayer>(s, stream);
    g.recorder.Record(true);
    mm.Run(player->end_s() - s.Since() + kTailS, [&](double t) {
      player->Tick(t);
      const auto& md = s.mode();
      const auto& st = s.robot_state();
      if (std::isnan(stood_at) && md.ground_mode == delta_msg_GM_STANDING && std::abs(PlaneTilt(st) - M_PI / 2) < 0.05)
        stood_at = t;
      if (!std::isnan(stood_at)) min_tilt = std::min(min_tilt, PlaneTilt(st));
      if (!adopted && md.motion_mode == delta_msg_MM_MANIPULATION && s.ik_status().active) {
        mm.Adopt();
        ee0 = mm.EndEffectorW();
        yaw0 = StandingYaw(st);
        adopted = true;
      }
      if (adopted) moved = Eigen::AngleAxisd(-yaw0, Eigen::Vector3d::UnitZ()) * (mm.EndEffectorW() - ee0);
      return !player->dropped();
    });
  }
  g.recorder.Record(false);
  int refused = 0;
  std::string requests;
  if (ok && !(why = player->Problem(adopted, &requests, &refused)).empty()) ok = false;
  if (ok && (moved.x() < 0.7 * kAskedM || moved.z() < 0.7 * kAskedM)) {
    char b[160];
    std::snprintf(b, sizeof b, "the end effector moved %.3f m forward and %.3f m up (asked %.2f m each)", moved.x(),
                  moved.z(), kAskedM);
    ok = false, why = b;
  }
  const bool standing = min_tilt > M_PI / 2 - 0.2;
  m.Set("scenario", g.result.name);
  m.Set("completed", ok);
  if (!ok) m.Set("failure", why);
  m.Set("requests", requests);
  m.Set("requests_refused", static_cast<double>(refused));
  m.Set("layout", player && player->pad().layout() ? player->pad().layout()->name : std::string("none"));
  m.Set("contact_link", static_cast<double>(s.robot_state().contact_link + 1));
  m.Set("ee_forward_m", moved.x());
  m.Set("ee_up_m", moved.z());
  m.Set("ee_sideways_m", moved.y());
  m.Set("min_plane_tilt_rad", min_tilt);
  m.Set("max_pitch_osc_rad", mm.max_pitch_osc_rad());
  m.Set("stayed_standing", standing);
  g.result.passed = ok && standing;
  char b[320];
  std::snprintf(b, sizeof b,
                "joystick_reach: %s; end effector %.3f m forward, %.3f m up (asked %.2f each), plane tilt >= %.3f rad; "
                "%s",
                ok ? "completed" : "not completed", moved.x(), moved.z(), kAskedM, min_tilt, requests.c_str());
  g.result.summary = b;
  g.Finish();
  g.result.failure = g.result.passed ? std::string() : (why.empty() ? "fell over" : why);
  return g.result;
}

}  // namespace delta::tools
