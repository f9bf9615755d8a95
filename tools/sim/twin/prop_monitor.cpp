#include "twin/prop_monitor.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "twin/mjcf_builder.hpp"

namespace delta::sim {

PropMonitor::PropMonitor(const Twin& twin, const Scene& scene, double start_yaw_rad) {
  const mjModel* m = twin.model();
  link_one_ = mj_name2id(m, mjOBJ_BODY, LinkBodyName(0).c_str());
  for (const auto& p : scene.props) {
    const int joint = mj_name2id(m, mjOBJ_JOINT, PropJointName(p).c_str());
    const int body = mj_name2id(m, mjOBJ_BODY, PropBodyName(p).c_str());
    if (joint < 0 || body < 0) throw std::runtime_error("twin: the model has no prop '" + p.name + "'");
    const int qpos = m->jnt_qposadr[joint];
    props_.push_back({p, qpos, m->jnt_dofadr[joint], body, PropFacingW(scene, p, start_yaw_rad),
                      Eigen::Map<const Eigen::Vector3d>(m->qpos0 + qpos)});
    // A site of the world's: its position is in the world frame.
    const int hand = mj_name2id(m, mjOBJ_SITE, (PropHandName(p) + "_site").c_str());
    if (hand >= 0) props_.back().hand_W = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * hand);
  }
}

Eigen::Isometry3d PropMonitor::InLinkOne(Twin& twin, int body) const {
  const mjData* d = twin.data();
  auto pose = [&](int b) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
    x.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * b);
    return x;
  };
  return pose(link_one_).inverse() * pose(body);
}

std::vector<PropReading> PropMonitor::Read(Twin& twin) {
  const mjModel* m = twin.model();
  mjData* d = twin.data();
  std::vector<PropReading> out;
  for (auto& t : props_) {
    PropReading r;
    r.name = t.spec.name;
    r.kind = t.spec.kind;
    const bool box = t.spec.kind == PropKind::kBox, free = IsFreeProp(t.spec);
    r.travel_m = free ? (Eigen::Map<const Eigen::Vector3d>(d->qpos + t.qpos) - t.start_W).norm() : d->qpos[t.qpos];
    if (box) {
      // The grip: where the box sat on link 1 at the last reading before the let-go.
      const Eigen::Isometry3d now = InLinkOne(twin, t.body);
      const bool held = twin.EqualityActive(PropHandName(t.spec));
      if (held || !t.grip_L1) t.grip_L1 = now;
      const Eigen::Isometry3d slip = t.grip_L1->inverse() * now;
      if (!held) {
        r.travel_m = slip.translation().norm();
        r.turn_rad = Eigen::AngleAxisd(slip.linear()).angle();
      }
    }
    r.velocity_mps = free ? Eigen::Map<const Eigen::Vector3d>(d->qvel + t.dof).norm() : d->qvel[t.dof];
    r.facing_rad = t.facing_rad;
    // Pressed in against the facing direction; opened along F's y (times the side it opens to).
    const Eigen::Vector3d facing(std::cos(t.facing_rad), std::sin(t.facing_rad), 0.0);
    r.axis_W = t.spec.kind == PropKind::kButton ? Eigen::Vector3d(-facing)
               : free                           ? facing
                      : Eigen::Vector3d(Eigen::Vector3d::UnitZ().cross(facing) * t.spec.opens_sign);
    // The button's face centre (its body origin) and the handle's centre (the panel's origin).
    r.p_W = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * t.body);
    r.active = t.spec.kind == PropKind::kButton ? r.travel_m >= t.spec.pressed_at_m
               : box                            ? !twin.EqualityActive(PropHandName(t.spec))
               : free                           ? twin.EqualityActive(PropMagnetName(t.spec))
                                                : r.travel_m >= t.spec.opening_m - 0.005;
    r.in_hand = t.spec.kind == PropKind::kTool && twin.EqualityActive(PropHandName(t.spec));
    r.hand_W = t.hand_W;
    for (int i = 0; i < d->ncon; ++i) {
      const int b1 = m->geom_bodyid[d->contact[i].geom1], b2 = m->geom_bodyid[d->contact[i].geom2];
      if (!((b1 == t.body && twin.IsRobotBody(b2)) || (b2 == t.body && twin.IsRobotBody(b1)))) continue;
      mjtNum f[6];
      mj_contactForce(m, d, i, f);
      r.robot_force_N += f[0];
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace delta::sim
