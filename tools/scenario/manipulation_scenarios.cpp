// Ground manipulation in lockstep (bringup/sim_manipulation.yaml): stand up, bring an end link
// onto the ground, switch to MANIPULATION, and move the end effector with the whole-body IK.
//   ee_reach: a target 10 cm forward and 10 cm up of where the end effector is, held 3 s; then
//   back, LOCOMOTION, the standard joints and down onto the frames (ManipulationMission::Leave).
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "scenario/manipulation_mission.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

ScenarioResult RunEeReach(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  GroundRun g(dds, out, "ee_reach", opt, {}, "", ManipulationBringup(opt));
  ManipulationMission mm(g);
  auto& m = g.result.metrics;
  std::string why;
  bool ok = mm.Enter(&why);
  double t_done = NAN;
  bool lying = false;
  if (ok) {
    const Eigen::Vector3d goal = mm.EndEffectorW() + Eigen::AngleAxisd(mm.plane().yaw, Eigen::Vector3d::UnitZ()) *
                                                         Eigen::Vector3d(0.10, 0, 0.10);
    const double t0 = g.session.Since();
    ok = mm.MoveTo(goal, 0.01, 3.0, 25.0, &why, [&](double t) {
      if (std::isnan(t_done) && (mm.EndEffectorW() - goal).norm() < 0.01) t_done = t - t0;
      return true;
    });
    lying = ok && mm.Leave(&why);
    ok = ok && lying;
  }
  g.recorder.Record(false);
  const bool standing = mm.min_tilt_rad() > M_PI / 2 - 0.2;
  m.Set("scenario", g.result.name);
  m.Set("completed", ok);
  if (!ok) m.Set("failure", why);
  m.Set("time_to_complete_s", t_done);
  m.Set("lying_at_end", lying);
  m.Set("leave_reaims", static_cast<double>(mm.leave_reaims()));
  m.Set("ee_err_rms_m", mm.ee_err_rms_m());
  m.Set("min_plane_tilt_rad", mm.min_tilt_rad());
  m.Set("max_pitch_osc_rad", mm.max_pitch_osc_rad());
  m.Set("stayed_standing", standing);
  g.result.passed = ok && standing;
  char b[256];
  std::snprintf(b, sizeof b,
                "ee_reach: %s; reached in %.1f s, rms error %.4f m over the 3 s hold, plane tilt >= %.3f rad",
                ok ? "completed" : "not completed", t_done, mm.ee_err_rms_m(), mm.min_tilt_rad());
  g.result.summary = b;
  g.Finish();
  g.result.failure = g.result.passed ? std::string() : (why.empty() ? "fell over" : why);
  return g.result;
}

}  // namespace delta::tools
