// grasp_flight (the paper's section VI-B, bringup/sim.yaml with the scene
// config/scenes/grasp_flight.yaml): take off, open the end links wider than the box, fly the
// grasp centre onto the box the twin's hand holds (from above, the links' plane through the
// box's lower part), grasp it by its width with its mass through the supervisor, wait for the
// hand to let go, then an xy step of 0.5 m and a yaw step of 0.5 rad (minimum-jerk, 3 s each),
// and land with it. Measured from the let-go to the landing: the CoG's position and attitude
// errors against the streamed reference, the box's slip on link 1 (the twin's truth), the
// thrust margin; then whether the robot landed still holding it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>

#include "delta/core/yaml_file.hpp"
#include "delta/model/grasp_geometry.hpp"
#include "delta/runtime/error.hpp"
#include "scenario/flight_run.hpp"
#include "scenario/grasp_flight.hpp"
#include "scenario/manipulation_mission.hpp"
#include "scenario/scene_prop.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kOpenGapM = 0.30;  // the end links' gap on the approach: the box's 0.15 m and 7.5 cm a side
constexpr double kAboveM = 0.25;    // the approach comes down from this far above the grip
// The links' plane through the box's centre: held at two contacts, the box would topple about
// the line between them if its CoG were above it (measured 4 cm below the centre: the 0.4 kg box
// turned out of the grip, the sponge's torsional friction is no hinge lock). Landing, it meets
// the floor 4.5 cm before the frames and slides up in the grip.
constexpr double kGripBelowCentreM = 0.0;
constexpr double kStepM = 0.5, kYawStepRad = 0.5, kMoveS = 3.0;

Eigen::Vector3d Position(const msg::RobotState& st) { return {st.p_WC_m[0], st.p_WC_m[1], st.p_WC_m[2]}; }
Eigen::Matrix3d Attitude(const msg::RobotState& st) {
  return Eigen::Quaterniond(st.q_WC[0], st.q_WC[1], st.q_WC[2], st.q_WC[3]).normalized().toRotationMatrix();
}

}  // namespace

BoxObject PrepareBox(const ScenarioOptions& opt, const std::string& out) {
  BoxObject b;
  b.scene = WithScene(opt, "grasp_flight.yaml").scene;
  YAML::Node scene = core::LoadYamlFile(b.scene, "scene file");
  YAML::Node box = ScenePropOfKind(scene, "box", b.scene, "grasp_flight");  // edits go to the scene
  if (opt.object_mass_kg > 0.0) {
    box["mass_kg"] = opt.object_mass_kg;
    std::filesystem::create_directories(out);
    b.scene = out + "/scene.yaml";
    std::ofstream(b.scene) << "# " << WithScene(opt, "grasp_flight.yaml").scene << " with the box's mass "
                           << opt.object_mass_kg << " kg\n"
                           << scene << "\n";
  }
  if (box["mass_kg"]) b.mass_kg = box["mass_kg"].as<double>();
  if (box["size_m"]) b.width_m = box["size_m"][1].as<double>();
  return b;
}

GraspFlight::GraspFlight(FlightRun& run)
    : run_(run),
      desc_(model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml")),
      stream_(run.session, [this](double t) { Observe(t); }) {}

void GraspFlight::Observe(double t) {
  run_.recorder.SetReference(stream_.ref());
  run_.recorder.Pump(t);
  const auto& c = run_.recorder.last_command();
  const Eigen::Vector3d thrust(c.thrust_N[0], c.thrust_N[1], c.thrust_N[2]);
  // The links lie level in hover: a rotor's vertical thrust is its thrust times cos(vectoring).
  double lift = 0.0;
  for (int i = 0; i < 3; ++i) lift += c.thrust_N[i] * std::cos(c.vectoring_rad[i]);
  if (std::isnan(released_at_s_)) {
    recent_.push_back({t, thrust, lift});
    while (recent_.front().t_s < t - 0.5) recent_.pop_front();
  } else {
    const double since = t - released_at_s_;
    if (since >= 0.5 && since < 1.0) {
      after_sum_N_ += thrust;
      ++after_n_;
    }
    if (since >= 1.0 && since < 3.0) lift_after_sum_N_ += lift, ++lift_after_n_;
  }
  if (!measuring_) return;
  const auto& st = run_.session.robot_state();
  max_pos_err_ = std::max(max_pos_err_, (Position(st) - stream_.ref().p).norm());
  const Eigen::Matrix3d R_ref = Eigen::AngleAxisd(stream_.ref().yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  max_att_err_ = std::max(max_att_err_, Eigen::AngleAxisd(R_ref.transpose() * Attitude(st)).angle());
  if (const auto* box = FindProp(run_.session.props(), "box"); box && box->active) {
    max_slip_ = std::max(max_slip_, box->travel_m);
    max_turn_ = std::max(max_turn_, box->turn_rad);
  }
}

bool GraspFlight::Open(std::string* why) {
  const auto q = model::EqualJointsForGap(desc_, kOpenGapM, why);
  if (!q) return false;
  const std::vector<double> open(q->data(), q->data() + q->size());
  if (!run_.session.Request(delta_msg_CMD_JOINTS, open, why)) return false;
  if (!WaitJoints(run_.session, run_.recorder, open, 20.0)) {
    *why = "the joints did not open to the approach shape within 20 s";
    return false;
  }
  return true;
}

Reference GraspFlight::GripPose(const msg::PropSample& box) {
  const std::vector<double> joints = run_.session.joints();
  model::Kinematics k(desc_);
  model::ComputeKinematics(desc_, k, Eigen::Map<const Eigen::VectorXd>(joints.data(), joints.size()),
                           Eigen::VectorXd::Zero(desc_.link_count()));
  const Eigen::Vector3d g_C = model::GraspCentre(desc_, k);
  const Eigen::Vector3d e_C = model::LastGraspFace(desc_, k) - model::FirstGraspFace(desc_, k);
  // The squeeze along the box's y: the gap's direction turned onto it, the nearer of the two ways.
  const double want = box.facing_yaw_rad + M_PI / 2 - std::atan2(e_C.y(), e_C.x());
  Reference r;
  r.yaw = std::remainder(stream_.ref().yaw + std::remainder(want - stream_.ref().yaw, M_PI), 2 * M_PI);
  const Eigen::Vector3d grip_W =
      Eigen::Vector3d(box.p_W_m[0], box.p_W_m[1], box.p_W_m[2]) - Eigen::Vector3d(0, 0, kGripBelowCentreM);
  r.p = grip_W - Eigen::AngleAxisd(r.yaw, Eigen::Vector3d::UnitZ()) * g_C;
  return r;
}

bool GraspFlight::Approach(std::string* why) {
  const msg::PropSample* box = FindProp(run_.session.props(), "box");
  if (!box) {
    *why = "the twin's scene has no prop 'box'";
    return false;
  }
  const msg::PropSample held = *box;
  const Reference grip = GripPose(held);
  const Eigen::Vector3d above = grip.p + Eigen::Vector3d(0, 0, kAboveM);
  Move(stream_.ref().p, grip.yaw, 8.0);
  Move(Eigen::Vector3d(stream_.ref().p.x(), stream_.ref().p.y(), above.z()), stream_.ref().yaw, kMoveS);
  Move(above, grip.yaw, std::max(kMoveS, (above - stream_.ref().p).norm() / 0.25));
  Move(grip.p, grip.yaw, 4.0);
  Hold(2.0);
  return true;
}

bool GraspFlight::Grasp(const BoxObject& box, std::string* why) {
  // The lift of the free hover at the grip, before the links touch the box.
  lift_before_N_ = RecentMean().second;
  if (!run_.session.Request(delta_msg_CMD_GRASP, {delta_msg_GRASP_BY_WIDTH, box.width_m, box.mass_kg}, why))
    return false;
  bool done = false;
  run_.session.RunFor(10.0, [&](double t) {
    Observe(t);
    const auto s = run_.session.mode().grasp_state;
    done = s == delta_msg_GRASP_HELD || s == delta_msg_GRASP_FAILED;
    return !done;
  });
  if (run_.session.mode().grasp_state != delta_msg_GRASP_HELD) {
    *why = std::string(run_.session.mode().grasp_status);
    return false;
  }
  held_at_s_ = run_.session.Since();
  bool let_go = false;
  run_.session.RunFor(5.0, [&](double t) {
    Observe(t);
    const auto* box = FindProp(run_.session.props(), "box");
    let_go = box && box->active;
    return !let_go;
  });
  if (!let_go) {
    *why = "the hand did not let go of the box within 5 s of the grasp holding";
    return false;
  }
  released_at_s_ = run_.session.Since();
  before_N_ = RecentMean().first;

  measuring_ = true;
  run_.recorder.Record(true);
  return true;
}

Eigen::Vector3d GraspFlight::release_thrust_change_N() const {
  if (after_n_ == 0) return Eigen::Vector3d::Constant(NAN);
  return after_sum_N_ / static_cast<double>(after_n_) - before_N_;
}

std::pair<Eigen::Vector3d, double> GraspFlight::RecentMean() const {
  std::pair<Eigen::Vector3d, double> m{Eigen::Vector3d::Constant(NAN), NAN};
  if (recent_.empty()) return m;
  m = {Eigen::Vector3d::Zero(), 0.0};
  for (const auto& s : recent_) m.first += s.thrust_N, m.second += s.lift_N;
  const double n = static_cast<double>(recent_.size());
  return {m.first / n, m.second / n};
}

double GraspFlight::thrust_estimated_mass_kg() const {
  if (lift_after_n_ == 0) return NAN;  // NaN too when lift_before_N_ was never taken
  return (lift_after_sum_N_ / static_cast<double>(lift_after_n_) - lift_before_N_) / desc_.gravity_mps2;
}

void GraspFlight::Steps() {
  Hold(3.0);
  const Eigen::Vector3d back = -kStepM * Eigen::Vector3d(std::cos(stream_.ref().yaw), std::sin(stream_.ref().yaw), 0.0);
  Move(stream_.ref().p + back, stream_.ref().yaw, kMoveS);
  Hold(5.0);
  Move(stream_.ref().p, stream_.ref().yaw + kYawStepRad, kMoveS);
  Hold(5.0);
  measuring_ = false;
  run_.recorder.Record(false);
}

ScenarioResult RunGraspFlight(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const BoxObject object = PrepareBox(opt, out);
  ScenarioOptions o = opt;
  o.scene = object.scene;
  FlightRun run(dds, out, "grasp_flight", o, 180);
  GraspFlight g(run);
  std::string why;
  Eigen::Vector3d from;
  double yaw = 0;
  if (!TakeOff(run.session, run.recorder, &from, &yaw, &why)) return run.Finish(out, why);
  g.Start({from + Eigen::Vector3d(0, 0, 0.8), yaw});
  g.Hold(2.0);
  if (!g.Open(&why) || !g.Approach(&why)) return run.Finish(out, why);
  if (!g.Grasp(object, &why)) {
    // Refused or failed: the box stays with the hand; the robot lands without it and ends safe.
    std::string landing;
    run.result.metrics.Set("landed", Land(run.session, run.recorder, &landing));
    return run.Finish(out, why);
  }
  g.Steps();
  const TrackingStats t = run.recorder.Stats();
  const bool landed = Land(run.session, run.recorder, &why);
  g.Hold(1.0);  // a grasp lost in the touchdown shows within the monitor's hold time
  const auto* box = FindProp(run.session.props(), "box");
  // On the floor the box still sits in the grip: the grasp held and the box touching both links.
  // It meets the floor 4.5 cm before the frames and slides up (landed_box_slip_m, 4 to 5.5 cm);
  // the squeeze falls as the frames' floor friction takes part of the servos' torque.
  const double landed_slip = box ? box->travel_m : NAN;
  const double landed_squeeze = box ? box->robot_force_N : 0.0;
  const bool holding = run.session.mode().grasp_state == delta_msg_GRASP_HELD;
  auto& m = run.result.metrics;
  FlightMetrics("grasp_flight", landed, t, m);
  m.Set("box_mass_kg", object.mass_kg);
  m.Set("thrust_estimated_mass_kg", g.thrust_estimated_mass_kg());
  m.Set("max_pos_err_m", g.max_pos_err_m());
  m.Set("max_att_err_rad", g.max_att_err_rad());
  m.Set("box_slip_m", g.max_slip_m());
  m.Set("box_turn_rad", g.max_turn_rad());
  m.Set("max_thrust_N", t.max_thrust_N);
  m.Set("thrust_margin_frac", 1.0 - t.max_thrust_N / kMaxThrustN);
  const Eigen::Vector3d dl = g.release_thrust_change_N();
  m.Set("release_thrust_change_N", dl);
  m.Set("release_thrust_signs_as_paper", dl.x() > 0 && dl.z() > 0 && dl.y() < 0);
  m.Set("held_to_let_go_s", g.released_at_s() - g.held_at_s());
  m.Set("landed_box_slip_m", landed_slip);
  m.Set("landed_holding", holding);
  m.Set("landed_squeeze_N", landed_squeeze);
  const bool tracked = g.max_pos_err_m() < 0.15 && g.max_att_err_rad() < 0.15;
  const bool kept = g.max_slip_m() <= 0.02 && g.max_turn_rad() <= 0.1;
  const bool margin = 1.0 - t.max_thrust_N / kMaxThrustN >= 0.10;
  const bool with_box = holding && landed_squeeze > 0.1;
  run.result.passed = landed && tracked && kept && margin && with_box;
  char b[320];
  std::snprintf(b, sizeof b,
                "grasp_flight: pos err <= %.3f m, att err <= %.3f rad (paper < 0.15), box slip %.1f mm / %.3f rad, "
                "thrust margin %.0f %%, landed %s holding %s",
                g.max_pos_err_m(), g.max_att_err_rad(), 1e3 * g.max_slip_m(), g.max_turn_rad(),
                100.0 * (1.0 - t.max_thrust_N / kMaxThrustN), landed ? "true" : "false", holding ? "true" : "false");
  run.result.summary = b;
  if (!landed) return run.Finish(out, why);
  if (!tracked) return run.Finish(out, "the CoG left the 0.15 m / 0.15 rad tube while carrying the box");
  if (!kept) return run.Finish(out, "the box slipped in the grasp (more than 2 cm or 0.1 rad)");
  if (!margin) return run.Finish(out, "a rotor came within 10 % of its thrust limit");
  if (!with_box) return run.Finish(out, "landed without the box in the grasp");
  return run.Finish(out, "");
}

}  // namespace delta::tools
