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

#include "recorded_pad.hpp"
#include "scenario/manipulation_mission.hpp"
#include "scenario/mode_request.hpp"
#include "scenario/scenario_result.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kClientPeriodS = 0.02;  // the client's 50 Hz
constexpr double kAskedM = 0.10;         // 2 s of full stick at the IK/teleop's 0.05 m/s, per direction
constexpr double kTailS = 3.0;           // watched after the stream's last record

// A request the stream made and the supervisor's answer to it.
struct PadRequestLog {
  uint32_t id = 0;
  std::string name;
  double t_s = 0.0;
  bool answered = false, accepted = false;
  std::string error;
};

std::string Describe(const std::vector<PadRequestLog>& log, int* refused) {
  std::string out;
  *refused = 0;
  for (const auto& r : log) {
    char b[64];
    std::snprintf(b, sizeof b, "%s@%.1fs ", r.name.c_str(), r.t_s);
    out += (out.empty() ? "" : "; ") + std::string(b) +
           (!r.answered  ? "unanswered"
            : r.accepted ? "accepted"
                         : "refused: " + r.error);
    *refused += r.answered && r.accepted ? 0 : 1;
  }
  return out;
}

// Plays the stream: publishes what the client would, every 20 ms, and collects the answers.
class PadPlayer {
 public:
  PadPlayer(ScenarioSession& s, const std::string& stream)
      : s_(s),
        pad_(teleop::LoadJsRecording(stream), teleop::LoadPadLayouts(SourceDir() + "/config/joystick")),
        t0_(s.Since()) {}
  void Tick(double t) {
    const teleop::TeleopFrame f = pad_.Tick(t - t0_);
    if (t - last_sent_ >= kClientPeriodS - 1e-6) {
      msg::TeleopCommand c{};
      c.deadman = f.deadman;
      for (int i = 0; i < 3; ++i) c.linear[i] = f.linear[i];
      c.angular[2] = f.yaw;
      c.buttons = pad_.buttons();
      s_.SendTeleop(c);
      last_sent_ = t;
      for (teleop::PadRequest r : f.requests) {
        const std::string name = teleop::RequestName(r);
        log_.push_back({s_.SendRequest(ModeCommandKindOf(name), {}, "teleop"), name, t - t0_});
      }
    }
    const auto& md = s_.mode();
    for (auto& r : log_) {
      if (r.answered || md.last_request_id != r.id) continue;
      r.answered = true;
      r.accepted = md.last_request_accepted;
      r.error = md.last_request_error;
    }
  }
  double end_s() const { return t0_ + pad_.duration_s(); }
  const std::vector<PadRequestLog>& log() const { return log_; }
  const teleop::RecordedPad& pad() const { return pad_; }

 private:
  ScenarioSession& s_;
  teleop::RecordedPad pad_;
  double t0_, last_sent_ = -1.0;
  std::vector<PadRequestLog> log_;
};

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
  bool adopted = false, armed = false, dropped = false;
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
      armed = armed || md.flight_state == delta_msg_FS_ARM_ON;
      // Armed, then anything but ARM_ON: a failsafe or a disarm the stream did not ask for.
      dropped = dropped || (armed && md.flight_state != delta_msg_FS_ARM_ON);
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
      return !dropped;
    });
  }
  g.recorder.Record(false);
  int refused = 0;
  const std::string requests = player ? Describe(player->log(), &refused) : "";
  if (ok && dropped) ok = false, why = "left ARM_ON: " + std::string(s.mode().last_transition_reason);
  if (ok && refused > 0) ok = false, why = "a request of the stream was refused or unanswered: " + requests;
  if (ok && !adopted) ok = false, why = "the IK never took over (" + std::string(s.ik_status().reason) + ")";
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
