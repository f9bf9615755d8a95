#include "twin/magnet.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Geometry>

#include "delta/model/end_effector.hpp"
#include "twin/mjcf_builder.hpp"

namespace delta::sim {

namespace {

Eigen::Isometry3d BodyPose(const mjData* d, int b) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
  x.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * b);
  return x;
}

}  // namespace

Magnet::Magnet(const Twin& twin, const Scene& scene, const model::RobotDescription& d, const Eigen::Vector2d& start_xy,
               double start_yaw_rad, MagnetRule rule)
    : rule_(rule) {
  const mjModel* m = twin.model();
  for (const auto& p : scene.props) {
    if (p.kind != PropKind::kTool) continue;
    if (d.magnet_link < 0)
      throw std::runtime_error(scene.path + ": tool '" + p.name + "' needs a magnet on the robot (" + d.source +
                               ": robot.magnet.link)");
    Tool t;
    t.name = p.name;
    t.magnet = PropMagnetName(p);
    t.hand = PropHandName(p);
    t.body = mj_name2id(m, mjOBJ_BODY, PropBodyName(p).c_str());
    t.link_body = mj_name2id(m, mjOBJ_BODY, LinkBodyName(d.magnet_link).c_str());
    if (t.body < 0 || t.link_body < 0) throw std::runtime_error("twin: the model has no tool '" + p.name + "'");
    t.half_size = 0.5 * p.box_size_m;
    t.point_L = model::EndEffectorL(d, d.magnet_link);
    t.hand_W = ScenePointW(scene, p.hand_m, start_xy, start_yaw_rad);
    t.hand_reach_m = p.hand_reach_m;
    tools_.push_back(t);
  }
}

Eigen::Vector3d Magnet::PointW(const Twin& twin, size_t t) const {
  return BodyPose(twin.data(), tools_[t].link_body) * tools_[t].point_L;
}

double Magnet::Gap(const Twin& twin, size_t t) const {
  const Eigen::Isometry3d tool = BodyPose(twin.data(), tools_[t].body);
  const Eigen::Vector3d p_T = tool.inverse() * PointW(twin, t);
  const Eigen::Vector3d h = tools_[t].half_size;
  return (p_T - p_T.cwiseMax(-h).cwiseMin(h)).norm();  // 0 inside the tool
}

std::vector<std::string> Magnet::Step(Twin& twin) {
  std::vector<std::string> events;
  char b[160];
  for (size_t i = 0; i < tools_.size(); ++i) {
    Tool& t = tools_[i];
    const bool attached = twin.EqualityActive(t.magnet);
    const Eigen::Vector3d rel = PointW(twin, i) - BodyPose(twin.data(), t.body).translation();
    const double speed = t.last_rel_W.allFinite() ? (rel - t.last_rel_W).norm() / twin.model()->opt.timestep : INFINITY;
    t.last_rel_W = rel;
    if (on_ && !attached && !twin.EqualityActive(t.hand)) {
      const double gap = Gap(twin, i);
      if (gap <= rule_.reach_m && speed < rule_.max_speed_mps) {
        twin.AttachWeld(t.magnet);
        std::snprintf(b, sizeof b, "the magnet picks up '%s' (%.1f mm from it at %.3f m/s)", t.name.c_str(), 1e3 * gap,
                      speed);
        events.push_back(b);
      }
    } else if (!on_ && attached) {
      twin.SetEqualityActive(t.magnet, false);
      const double to_hand = (BodyPose(twin.data(), t.body).translation() - t.hand_W).norm();
      if (to_hand <= t.hand_reach_m) {
        // The person takes the tool away: it no longer touches the robot (held fixed where it
        // sits against the end effector, it would pin the flying robot to a point in space).
        twin.AttachWeld(t.hand);
        twin.DisableCollisions(t.body);
        std::snprintf(b, sizeof b, "the magnet lets go of '%s' and the hand takes it (%.2f m from the hand)",
                      t.name.c_str(), to_hand);
      } else {
        std::snprintf(b, sizeof b, "the magnet lets go of '%s' %.2f m from the hand: it falls", t.name.c_str(),
                      to_hand);
      }
      events.push_back(b);
    }
  }
  return events;
}

}  // namespace delta::sim
