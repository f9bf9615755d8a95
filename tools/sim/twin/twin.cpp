#include "twin/twin.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <Eigen/Geometry>

#include "delta/model/rotor_power.hpp"

namespace delta::sim {

Twin::Twin(const model::RobotDescription& d, const MjcfOptions& o, MotorModel motors, unsigned seed)
    : desc_(d), motors_(motors), rng_(seed) {
  const std::string xml = BuildMjcf(d, o);
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "delta_twin.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo VFS: cannot allocate the model file");
  const int idx = mj_findFileVFS(&vfs, name);
  std::memcpy(vfs.filedata[idx], xml.data(), xml.size());
  char error[1024] = {0};
  model_ = mj_loadXML(name, &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!model_) throw std::runtime_error(std::string("generated MuJoCo model does not compile: ") + error);
  data_ = mj_makeData(model_);
  // Scene objects may have joints of their own: the robot's free joint is found by name.
  const int root = Id(mjOBJ_JOINT, "root");
  root_qpos_ = model_->jnt_qposadr[root];
  root_dof_ = model_->jnt_dofadr[root];
  robot_root_body_ = model_->body_rootid[Id(mjOBJ_BODY, LinkBodyName(d.baselink))];
  const int n = d.link_count();
  for (int j = 0; j < d.joint_count(); ++j) {
    joint_qpos_.push_back(model_->jnt_qposadr[Id(mjOBJ_JOINT, JointName(j))]);
    joint_act_.push_back(Id(mjOBJ_ACTUATOR, "servo_" + JointName(j)));
  }
  for (int i = 0; i < n; ++i) {
    gimbal_qpos_.push_back(model_->jnt_qposadr[Id(mjOBJ_JOINT, GimbalJointName(i))]);
    gimbal_act_.push_back(Id(mjOBJ_ACTUATOR, "servo_" + GimbalJointName(i)));
    thrust_act_.push_back(Id(mjOBJ_ACTUATOR, "thrust" + std::to_string(i + 1)));
  }
  acc_adr_ = model_->sensor_adr[Id(mjOBJ_SENSOR, "acc")];
  gyro_adr_ = model_->sensor_adr[Id(mjOBJ_SENSOR, "gyro")];
  thrust_cmd_.assign(static_cast<size_t>(n), 0.0);
  thrust_.assign(static_cast<size_t>(n), 0.0);
  perturbation_ = Perturbation::Nominal(n);
  Reset();
}

void Twin::Apply(const Perturbation& p) {
  if (static_cast<int>(p.thrust_gain.size()) != desc_.link_count())
    throw std::runtime_error("twin: perturbation for another rotor count");
  // Every body of the robot scaled (not the scene's): the shape's CoG stays where it was, the
  // total mass moves.
  double total = 0.0;
  for (int b = 1; b < model_->nbody; ++b) {
    if (!IsRobotBody(b)) continue;
    model_->body_mass[b] *= p.mass_scale;
    for (int k = 0; k < 3; ++k) model_->body_inertia[3 * b + k] *= p.mass_scale;
    total += model_->body_mass[b];
  }
  // The whole robot's CoG moves by the offset when the baselink's own moves by offset x M / m_b.
  const int base = Id(mjOBJ_BODY, LinkBodyName(desc_.baselink));
  for (int k = 0; k < 3; ++k) model_->body_ipos[3 * base + k] += p.cog_offset_m[k] * total / model_->body_mass[base];
  mj_setConst(model_, data_);
  perturbation_ = p;
  Reset();
}

Twin::~Twin() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

int Twin::Id(mjtObj type, const std::string& name) const {
  const int id = mj_name2id(model_, type, name.c_str());
  if (id < 0) throw std::runtime_error("generated MuJoCo model has no '" + name + "'");
  return id;
}

void Twin::Reset() {
  mj_resetData(model_, data_);
  double* root = data_->qpos + root_qpos_;
  root[0] += perturbation_.start_xy.x();
  root[1] += perturbation_.start_xy.y();
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(perturbation_.start_yaw_rad, Eigen::Vector3d::UnitZ()));
  root[3] = yaw.w();
  root[4] = yaw.x();
  root[5] = yaw.y();
  root[6] = yaw.z();
  std::vector<double> q(desc_.standard_joint_angles_rad.data(),
                        desc_.standard_joint_angles_rad.data() + desc_.joint_count());
  SetShape(q, std::vector<double>(static_cast<size_t>(desc_.link_count()), 0.0));
  SetJointTargets(q);
  SetGimbalTargets(std::vector<double>(static_cast<size_t>(desc_.link_count()), 0.0));
  // Set-points start where the servos are (no slew from zero at start-up).
  for (size_t j = 0; j < joint_act_.size(); ++j) data_->ctrl[joint_act_[j]] = joint_target_[j];
  for (size_t i = 0; i < gimbal_act_.size(); ++i) data_->ctrl[gimbal_act_[i]] = gimbal_target_[i];
  std::fill(thrust_cmd_.begin(), thrust_cmd_.end(), 0.0);
  std::fill(thrust_.begin(), thrust_.end(), 0.0);
  mj_forward(model_, data_);
}

void Twin::SetShape(const std::vector<double>& q, const std::vector<double>& phi) {
  for (size_t j = 0; j < joint_qpos_.size() && j < q.size(); ++j) data_->qpos[joint_qpos_[j]] = q[j];
  for (size_t i = 0; i < gimbal_qpos_.size() && i < phi.size(); ++i) data_->qpos[gimbal_qpos_[i]] = phi[i];
  mj_kinematics(model_, data_);
}

void Twin::SetThrustCommand(const std::vector<double>& t) {
  for (size_t i = 0; i < thrust_cmd_.size() && i < t.size(); ++i) thrust_cmd_[i] = t[i];
}

void Twin::SetJointTargets(const std::vector<double>& q) {
  joint_target_.assign(q.begin(), q.end());
  // A target at the 120 deg stop presses slightly into it, as the real servo holds the wheel shape.
  for (auto& t : joint_target_) {
    if (t >= desc_.joint.upper_rad - 1e-6) t = desc_.joint.upper_rad + 0.05;
  }
}

void Twin::SetGimbalTargets(const std::vector<double>& phi) { gimbal_target_.assign(phi.begin(), phi.end()); }

void Twin::AddDisturbance(int link, double t_s, double duration_s, const Eigen::Vector3d& f,
                          const Eigen::Vector3d& tau) {
  disturbances_.push_back({Id(mjOBJ_BODY, LinkBodyName(link)), t_s, duration_s, f, tau});
}

void Twin::Step() {
  const double dt = model_->opt.timestep;
  // Servo set-points move at most at the servos' rate limits.
  auto slew = [dt](double& ctrl, double target, double rate) {
    ctrl += std::clamp(target - ctrl, -rate * dt, rate * dt);
  };
  for (size_t j = 0; j < joint_act_.size() && j < joint_target_.size(); ++j)
    slew(data_->ctrl[joint_act_[j]], joint_target_[j], desc_.joint.rate_limit_radps);
  for (size_t i = 0; i < gimbal_act_.size() && i < gimbal_target_.size(); ++i)
    slew(data_->ctrl[gimbal_act_[i]], gimbal_target_[i], desc_.vectoring.rate_limit_radps);
  // Cleared first, then summed: several disturbances may act on one body, at different times.
  for (const auto& d : disturbances_) std::fill_n(data_->xfrc_applied + 6 * d.body, 6, 0.0);
  for (const auto& d : disturbances_) {
    if (data_->time + 1e-12 < d.t || data_->time >= d.t + d.duration) continue;
    for (int k = 0; k < 3; ++k) {
      data_->xfrc_applied[6 * d.body + k] += d.f[k];
      data_->xfrc_applied[6 * d.body + 3 + k] += d.tau[k];
    }
  }
  std::normal_distribution<double> noise(0.0, motors_.noise_std_N);
  for (size_t i = 0; i < thrust_.size(); ++i) {
    const double target = thrust_cmd_[i];
    thrust_[i] += (target - thrust_[i]) * (dt / (motors_.time_constant_s + dt));
    const double applied =
        thrust_[i] > 0.0 ? std::max(0.0, perturbation_.thrust_gain[i] * thrust_[i] + noise(rng_)) : 0.0;
    data_->ctrl[thrust_act_[i]] = applied;
  }
  mj_step(model_, data_);
}

Eigen::Vector3d Twin::BasePosition() const { return Eigen::Map<const Eigen::Vector3d>(data_->qpos + root_qpos_); }

// The free joint's first three velocities are the baselink's linear velocity in world.
Eigen::Vector3d Twin::BaseVelocity() const { return Eigen::Map<const Eigen::Vector3d>(data_->qvel + root_dof_); }

int Twin::FloorContacts() const {
  const int ground = mj_name2id(model_, mjOBJ_GEOM, "ground");
  int n = 0;
  for (int i = 0; i < data_->ncon; ++i) n += data_->contact[i].geom1 == ground || data_->contact[i].geom2 == ground;
  return n;
}

Eigen::Matrix3d Twin::BaseRotation() const {
  const double* r = data_->qpos + root_qpos_;
  const Eigen::Quaterniond q(r[3], r[4], r[5], r[6]);
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d Twin::SiteInBase(const std::string& site) const {
  const int id = Id(mjOBJ_SITE, site);
  const Eigen::Vector3d p(data_->site_xpos[3 * id], data_->site_xpos[3 * id + 1], data_->site_xpos[3 * id + 2]);
  return BaseRotation().transpose() * (p - BasePosition());
}

Eigen::Vector3d Twin::ImuAccel() const { return Eigen::Vector3d(data_->sensordata + acc_adr_); }
Eigen::Vector3d Twin::ImuGyro() const { return Eigen::Vector3d(data_->sensordata + gyro_adr_); }

std::vector<double> Twin::JointAngles() const {
  std::vector<double> q;
  for (int a : joint_qpos_) q.push_back(data_->qpos[a]);
  return q;
}

bool Twin::SetEqualityActive(const std::string& name, bool active) {
  const int e = mj_name2id(model_, mjOBJ_EQUALITY, name.c_str());
  if (e < 0) return false;
  model_->eq_active[e] = active ? 1 : 0;  // MuJoCo 2.2 keeps it in the model
  return true;
}

bool Twin::AttachWeld(const std::string& name) {
  const int e = mj_name2id(model_, mjOBJ_EQUALITY, name.c_str());
  if (e < 0 || model_->eq_type[e] != mjEQ_WELD) return false;
  auto pose = [&](int b) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(data_->xmat + 9 * b);
    x.translation() = Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * b);
    return x;
  };
  const Eigen::Isometry3d rel = pose(model_->eq_obj1id[e]).inverse() * pose(model_->eq_obj2id[e]);
  const Eigen::Quaterniond q(rel.linear());
  // MuJoCo 2.2's weld data: anchor (3), body2's position (3) and orientation (4, w first) in
  // body1's frame, torque scale (1).
  mjtNum* w = model_->eq_data + mjNEQDATA * e;
  for (int k = 0; k < 3; ++k) w[k] = 0.0, w[3 + k] = rel.translation()[k];
  w[6] = q.w(), w[7] = q.x(), w[8] = q.y(), w[9] = q.z();
  w[10] = 1.0;
  model_->eq_active[e] = 1;
  return true;
}

void Twin::DisableCollisions(int body) {
  for (int g = 0; g < model_->ngeom; ++g) {
    if (model_->geom_bodyid[g] == body) model_->geom_contype[g] = model_->geom_conaffinity[g] = 0;
  }
}

bool Twin::EqualityActive(const std::string& name) const {
  const int e = mj_name2id(model_, mjOBJ_EQUALITY, name.c_str());
  return e >= 0 && model_->eq_active[e] != 0;
}

std::vector<double> Twin::JointLoads() const {
  std::vector<double> load;
  for (int a : joint_act_) load.push_back(data_->actuator_force[a] / desc_.joint.stall_torque_Nm);
  return load;
}

std::vector<double> Twin::GimbalAngles() const {
  std::vector<double> q;
  for (int a : gimbal_qpos_) q.push_back(data_->qpos[a]);
  return q;
}

double Twin::MotorPower_W() const {
  double p = 0;
  for (double t : thrust_) p += model::RotorPower_W(t);
  return p;
}

std::vector<double> Twin::StateVector() const {
  std::vector<double> s(data_->qpos, data_->qpos + model_->nq);
  s.insert(s.end(), data_->qvel, data_->qvel + model_->nv);
  s.push_back(data_->time);
  return s;
}

}  // namespace delta::sim
