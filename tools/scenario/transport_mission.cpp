#include "scenario/transport_mission.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "delta/core/yaml_file.hpp"
#include "delta/model/end_effector.hpp"
#include "delta/runtime/error.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/scene_prop.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kRollRateRadps = 0.65;  // as air_ground: about 0.26 m/s
// The end link's reach of the floor ahead of the contact (the IK's, the links' arcs 1 cm above the
// floor: 0.5-0.9 m at the tool's height).
constexpr double kReachNearM = 0.5, kReachFarM = 0.8;
constexpr double kMaxSideM = 0.25;
constexpr double kAboveToolM = 0.004;      // the magnet's point above the tool's top: inside its 1 cm reach
constexpr double kLiftM = 0.08;            // the tool lifted off the floor before the links move back
constexpr double kStageBeforeHandM = 0.8;  // the joints open here, short of the hand
constexpr double kHandOverRadiusM = 0.15, kHandOverHoldS = 1.0;
constexpr double kBackAwayM = 1.2;
constexpr double kSettleS = 2.0;  // on the frames before the take-off

Eigen::Vector3d P(const double* v) { return {v[0], v[1], v[2]}; }

std::string Fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

TransportTarget ReadTransportScene(const std::string& scene_path) {
  // The tool's size and mass as the scene gives them (the defaults: twin/scene.hpp's).
  const YAML::Node p = ScenePropOfKind(core::LoadYamlFile(scene_path, "scene file"), "tool", scene_path, "transport");
  TransportTarget t;
  if (p["size_m"]) t.tool_height_m = p["size_m"][2].as<double>();
  if (p["mass_kg"]) t.tool_mass_kg = p["mass_kg"].as<double>();
  return t;
}

TransportMission::TransportMission(GroundRun& g, const TransportTarget& target)
    : g_(g),
      target_(target),
      desc_(model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml")),
      kin_(desc_),
      mm_(g),
      stream_(g.session, [this](double t) {
        g_.recorder.SetReference(stream_.ref());
        g_.recorder.Pump(t);
        Observe(t);
      }) {}

const msg::PropSample* TransportMission::Tool() { return FindProp(g_.session.props(), "tool"); }

void TransportMission::Observe(double) {
  ScenarioSession& s = g_.session;
  const auto& mode = s.mode();
  if (const auto* tool = Tool()) {
    if (tool->active && attached_at_s_ < 0) attached_at_s_ = s.Since();
    if (attached_at_s_ >= 0 && !handing_over_ && !tool->active) dropped_ = true;
  }
  const auto& c = g_.recorder.last_command();
  double total = 0.0;
  for (int i = 0; i < c.rotor_count; ++i) total += c.thrust_N[i];
  const bool on_ground = mode.ground_mode == delta_msg_GM_STANDING || mode.ground_mode == delta_msg_GM_ROLLING;
  if (c.armed && on_ground) ground_thrust_ += total, ++ground_n_;
  if (c.armed && mode.flight_state == delta_msg_FS_HOVER) flight_thrust_ += total, ++flight_n_;
  force_landed_ = force_landed_ || mode.flight_state == delta_msg_FS_FORCE_LANDING;
  // The touchdown: the supervisor's LAND -> STOP, at the descent speed of the tick before.
  if (last_fs_ == delta_msg_FS_LAND && mode.flight_state == delta_msg_FS_STOP) touchdown_speed_ = -last_vz_;
  last_fs_ = mode.flight_state;
  last_vz_ = s.robot_state().v_WC_mps[2];
}

void TransportMission::Run(double seconds, const std::function<bool(double)>& each) {
  mm_.Run(seconds, [&](double t) {
    Observe(t);
    return !each || each(t);
  });
}

Eigen::Vector3d TransportMission::MagnetPointW() {
  const msg::RobotState& st = g_.session.robot_state();
  Eigen::VectorXd q(desc_.joint_count());
  for (int j = 0; j < desc_.joint_count(); ++j) q[j] = st.joint_angle_rad[j];
  model::ComputeKinematics(desc_, kin_, q, Eigen::VectorXd::Zero(desc_.link_count()));
  const Eigen::Quaterniond q_WB(st.q_WB[0], st.q_WB[1], st.q_WB[2], st.q_WB[3]);
  const size_t l = static_cast<size_t>(desc_.magnet_link);
  return P(st.p_WC_m) +
         q_WB.normalized() * (kin_.X_BL[l] * model::EndEffectorL(desc_, desc_.magnet_link) - kin_.p_BCo_B);
}

bool TransportMission::RollToTool(std::string* why) {
  ScenarioSession& s = g_.session;
  if (!ArmAndStand(s, g_.recorder, why)) return false;
  const msg::PropSample* tool = Tool();
  if (!tool) return *why = "the twin's scene has no prop 'tool'", false;
  const Eigen::Vector2d tool_xy(tool->p_W_m[0], tool->p_W_m[1]);
  hand_W_ = P(tool->hand_W_m);
  const Eigen::Vector2d start = P(s.robot_state().p_WC_m).head<2>();
  auto to_tool = [&] { return (tool_xy - P(s.robot_state().p_WContact_m).head<2>()).norm(); };
  // Stop where the end link without the magnet carries the robot near the middle of its arc and
  // the tool lies within the other end link's reach of the floor ahead.
  const int other = desc_.magnet_link == 0 ? desc_.link_count() - 1 : 0;
  auto in_place = [&] {
    const auto& st = s.robot_state();
    return st.contact_valid && st.contact_link == other && std::abs(st.contact_arc_angle_rad - M_PI / 2) < 0.25 &&
           to_tool() <= kReachFarM;
  };
  // The end effector reaches in the links' plane, which the roll moves along: a tool far to the
  // side of that line cannot be reached by rolling (the turn at the end corrects a few degrees).
  const double heading = StandingYaw(s.robot_state());
  const Eigen::Vector2d ahead(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d rel = tool_xy - P(s.robot_state().p_WContact_m).head<2>();
  const double side = ahead.x() * rel.y() - ahead.y() * rel.x();
  if (std::abs(side) > kMaxSideM || rel.dot(ahead) < kReachNearM)
    return *why =
               Fmt("the tool lies %.2f m ahead and %.2f m to the side of the line the robot rolls along (reachable: "
                   "ahead, within %.2f m of the line)",
                   rel.dot(ahead), side, kMaxSideM),
           false;
  if (!s.Request(delta_msg_CMD_ROLL, {kRollRateRadps, 0.0}, why)) return false;
  double nearest = INFINITY;
  Run(40.0, [&](double) {
    nearest = std::min(nearest, to_tool());
    return !in_place() && to_tool() > kReachNearM && to_tool() < nearest + 0.1;  // not past it
  });
  if (!s.Request(delta_msg_CMD_ROLL, {0.0, 0.0}, why)) return false;
  Run(2.0, {});
  rolled_m_ = (P(s.robot_state().p_WC_m).head<2>() - start).norm();
  const auto& st = s.robot_state();
  if (!st.contact_valid || st.contact_link != other || std::abs(st.contact_arc_angle_rad - M_PI / 2) > 0.4)
    return *why = Fmt("stopped %.2f m from the tool without link %.0f under the robot", to_tool(), other + 1.0), false;
  if (to_tool() < kReachNearM || to_tool() > kReachFarM + 0.1)
    return *why = Fmt("stopped %.2f m from the tool, outside the reach of %.2f-%.2f m", to_tool(), kReachNearM,
                      kReachFarM),
           false;
  return true;
}

bool TransportMission::PickUp(std::string* why) {
  ScenarioSession& s = g_.session;
  if (!s.Request(delta_msg_CMD_MANIPULATION, {}, why)) return false;
  mm_.Adopt();
  Run(0.5, [&](double) { return !s.ik_status().active; });
  if (!s.ik_status().active) return *why = std::string("the IK did not take over: ") + s.ik_status().reason, false;
  // The tool's mass with the magnet: the flight model carries it from the take-off to the hand-over.
  if (!s.Request(delta_msg_CMD_MAGNET, {1.0, target_.tool_mass_kg}, why)) return false;
  const Eigen::Vector3d top = P(Tool()->p_W_m) + Eigen::Vector3d(0, 0, 0.5 * target_.tool_height_m + kAboveToolM);
  const Eigen::Vector3d top_P = mm_.plane().ToPlane(top);
  if (!mm_.TurnTo(mm_.plane().yaw + std::atan2(top_P.y(), top_P.x()), 10.0, why)) return false;
  auto attached = [&] { return attached_at_s_ >= 0; };
  // Above the tool first, then down onto it (a reach along the floor would push it away).
  if (!mm_.MoveTo(top + Eigen::Vector3d(0, 0, 0.05), 0.01, 0.5, 40.0, why, [&](double t) { return Observe(t), true; }))
    return false;
  std::string reach;
  mm_.MoveTo(top, 0.006, 1.0, 20.0, &reach, [&](double t) { return Observe(t), !attached(); });
  Run(1.0, [&](double) { return !attached(); });
  if (!attached()) {
    const Eigen::Vector3d e = mm_.EndEffectorW() - top;
    *why = Fmt("the magnet did not pick the tool up: its point %.1f mm from the target above it (%.1f mm up)",
               1e3 * e.norm(), 1e3 * e.z()) +
           (reach.empty() ? "" : "; " + reach);
    return false;
  }
  // Lift it clear of the floor before the links move back: what matters is the tool off the
  // floor (with the tool on it the end effector settles a little short of its target).
  const double lay_z = Tool()->p_W_m[2];
  std::string lift;
  if (!mm_.MoveTo(top + Eigen::Vector3d(0, 0, kLiftM), 0.02, 0.5, 20.0, &lift,
                  [&](double t) { return Observe(t), true; }) &&
      Tool()->p_W_m[2] < lay_z + 0.5 * kLiftM)
    return *why = Fmt("the tool only %.3f m off the floor: ", Tool()->p_W_m[2] - lay_z) + lift, false;
  return true;
}

bool TransportMission::TakeOff(std::string* why) {
  ScenarioSession& s = g_.session;
  // From rest on the frames: the down ends as the plane levels, with the robot still settling
  // (seed 338 asked to fly 0.13 m/s into the touchdown and the hand-over from the ground
  // allocator stepped the gimbals 0.20 rad between two commands).
  Run(kSettleS, {});
  if (!s.Request(delta_msg_CMD_FLY, {}, why)) return false;
  if (!s.WaitMode(delta_msg_FS_HOVER, 25.0, [&](double t) { g_.recorder.Pump(t), Observe(t); }))
    return *why = "not HOVER within 25 s of fly: " + std::string(s.mode().last_transition_reason), false;
  const msg::RobotState& st = s.robot_state();
  const Eigen::Quaterniond q(st.q_WC[0], st.q_WC[1], st.q_WC[2], st.q_WC[3]);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  stream_.Start({P(st.p_WC_m), std::atan2(R(1, 0), R(0, 0))});
  stream_.Hold(2.0);
  return true;
}

Reference TransportMission::PoseForMagnetAt(const Eigen::Vector3d& point_W, double heading) {
  const std::vector<double> joints = g_.session.joints();
  model::ComputeKinematics(desc_, kin_, Eigen::Map<const Eigen::VectorXd>(joints.data(), joints.size()),
                           Eigen::VectorXd::Zero(desc_.link_count()));
  const Eigen::Vector3d m_C = model::MagnetPointC(desc_, kin_);
  Reference r;
  r.yaw = std::remainder(heading - std::atan2(m_C.y(), m_C.x()), 2 * M_PI);
  r.p = point_W - Eigen::AngleAxisd(r.yaw, Eigen::Vector3d::UnitZ()) * m_C;
  return r;
}

bool TransportMission::FlyToHand(std::string* why) {
  ScenarioSession& s = g_.session;
  const Eigen::Vector3d from = stream_.ref().p;
  const Eigen::Vector2d d2 = (hand_W_.head<2>() - from.head<2>()).normalized();
  const double heading = std::atan2(d2.y(), d2.x());
  const Eigen::Vector3d d(d2.x(), d2.y(), 0.0);
  const Eigen::VectorXd* open = desc_.NamedShape("open");
  if (!open) return *why = desc_.source + ": no shape 'open' to reach with", false;
  const std::vector<double> q(open->data(), open->data() + open->size());
  // Towards the hand in the shape of now, the joints opening on the way.
  const Reference stage = PoseForMagnetAt(hand_W_ - kStageBeforeHandM * d, heading);
  if (!s.Request(delta_msg_CMD_JOINTS, q, why)) return false;
  stream_.Move(stage.p, stage.yaw, std::max(6.0, (stage.p - from).norm() / 0.3));
  if (!WaitJoints(g_.session, q, 25.0, [&](double t) { stream_.Observe(t); }))
    return *why = "the joints did not open within 25 s of the request in flight", false;
  const Reference staged = PoseForMagnetAt(hand_W_ - kStageBeforeHandM * d, heading);
  stream_.Move(staged.p, staged.yaw, 4.0);
  const Reference at = PoseForMagnetAt(hand_W_, heading);
  stream_.Move(at.p, at.yaw, 5.0);
  // As a pilot watching the tip: once settled, the reference moves by the tip's remaining error
  // (the hover holds the CoG, the tip sits a little off it with the tool's weight on the link).
  stream_.Hold(2.0);
  stream_.Move(stream_.ref().p + (hand_W_ - MagnetPointW()), stream_.ref().yaw, 2.0);
  return true;
}

bool TransportMission::HandOver(std::string* why) {
  ScenarioSession& s = g_.session;
  double within_since = -1.0, nearest = INFINITY;
  bool held = false;
  s.RunFor(10.0, [&](double t) {
    stream_.Observe(t);
    const double e = (MagnetPointW() - hand_W_).norm();
    nearest = std::min(nearest, e);
    within_since = e < kHandOverRadiusM ? (within_since < 0 ? t : within_since) : -1.0;
    held = within_since >= 0 && t - within_since >= kHandOverHoldS;
    return !held;
  });
  if (!held) return *why = Fmt("the magnet's point came within %.3f m of the hand at best in 10 s", nearest), false;
  handover_height_m_ = MagnetPointW().z();
  handover_distance_m_ = (MagnetPointW() - hand_W_).norm();
  handing_over_ = true;
  if (!s.Request(delta_msg_CMD_MAGNET, {0.0, delta_msg_MAGNET_HANDOVER}, why)) return false;
  bool taken = false;
  s.RunFor(2.0, [&](double t) {
    stream_.Observe(t);
    taken = Tool() && Tool()->in_hand;
    return !taken;
  });
  if (!taken) return *why = "the hand did not take the tool within 2 s of the magnet's release", false;
  stream_.Hold(1.0);
  return true;
}

bool TransportMission::BackAwayAndLand(std::string* why) {
  ScenarioSession& s = g_.session;
  const Reference at = stream_.ref();
  const Eigen::Vector3d d = (hand_W_ - at.p).normalized();
  const std::vector<double> standard(desc_.standard_joint_angles_rad.data(),
                                     desc_.standard_joint_angles_rad.data() + desc_.joint_count());
  stream_.Move(at.p - kBackAwayM * Eigen::Vector3d(d.x(), d.y(), 0.0), at.yaw, 5.0);
  if (!s.Request(delta_msg_CMD_JOINTS, standard, why)) return false;
  if (!WaitJoints(g_.session, standard, 25.0, [&](double t) { stream_.Observe(t); }))
    return *why = "the joints did not come back to the standard shape within 25 s", false;
  stream_.Move(Eigen::Vector3d(stream_.ref().p.x(), stream_.ref().p.y(), 0.8), stream_.ref().yaw, 5.0);
  stream_.Hold(2.0);
  return Land(s, g_.recorder, why, [this](double t) { Observe(t); });
}

bool TransportMission::EndSafe(std::string* how) {
  ScenarioSession& s = g_.session;
  const auto& m = s.mode();
  std::string why;
  if (m.ground_mode == delta_msg_GM_FLYING && m.flight_state != delta_msg_FS_ARM_OFF) {
    // In the air: land with whatever the magnet holds.
    if (!Land(s, g_.recorder, &why, [this](double t) { Observe(t); })) return *how = "landing: " + why, false;
    return *how = "landed and disarmed", true;
  }
  if (m.ground_mode == delta_msg_GM_STANDING || m.ground_mode == delta_msg_GM_ROLLING) {
    // Standing: as an operator, locomotion, the standard joints, down onto the frames, disarm.
    const std::vector<double> standard(desc_.standard_joint_angles_rad.data(),
                                       desc_.standard_joint_angles_rad.data() + desc_.joint_count());
    if (m.motion_mode == delta_msg_MM_MANIPULATION && !s.Request(delta_msg_CMD_LOCOMOTION, {}, &why))
      return *how = "locomotion: " + why, false;
    if (!s.Request(delta_msg_CMD_ROLL, {0.0, 0.0}, &why) || !s.Request(delta_msg_CMD_JOINTS, standard, &why))
      return *how = why, false;
    Run(4.0, {});
    if (!s.Request(delta_msg_CMD_DOWN, {}, &why)) return *how = "down: " + why, false;
    Run(8.0, [&](double) { return PlaneTilt(s.robot_state()) > 0.05; });
  }
  if (s.mode().flight_state != delta_msg_FS_ARM_OFF && !s.Request(delta_msg_CMD_DISARM, {}, &why))
    return *how = "disarm: " + why, false;
  if (!s.WaitBoardDisarmed(2.0, &why, [&](double t) { g_.recorder.Pump(t), Observe(t); })) return *how = why, false;
  *how = PlaneTilt(s.robot_state()) < 0.1 ? "lying on the frames, disarmed" : "disarmed, not lying";
  return true;
}

}  // namespace delta::tools
