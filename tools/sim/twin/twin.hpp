#pragma once
// The MuJoCo twin of the robot: the generated model, its state, and the actuator interface
// (rotor thrusts with a first-order motor lag and a dead zone, servo targets), stepped at 1 kHz.
// Deterministic: no global RNG; noise comes from the caller's seeded generator.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "delta/model/robot_description.hpp"
#include "twin/mjcf_builder.hpp"
#include "twin/perturbation.hpp"

namespace delta::sim {

struct MotorModel {
  double time_constant_s = 0.02;  // first-order lag of thrust
  double noise_std_N = 0.05;      // per step
};

class Twin {
 public:
  // Throws std::runtime_error with MuJoCo's message when the generated model does not compile.
  Twin(const model::RobotDescription& d, const MjcfOptions& o = {}, MotorModel motors = {}, unsigned seed = 1);
  ~Twin();
  Twin(const Twin&) = delete;
  Twin& operator=(const Twin&) = delete;

  // Standard shape, gimbals at zero, at rest at the configured height (at the perturbation's
  // start position and yaw).
  void Reset();
  // Makes this twin the perturbed robot of a seed (perturbation.hpp) and resets it.
  void Apply(const Perturbation& p);
  void SetThrustCommand(const std::vector<double>& thrust_N);  // clamped by ctrlrange (reported)
  void SetJointTargets(const std::vector<double>& q_rad);
  void SetGimbalTargets(const std::vector<double>& phi_rad);
  // Joint angles set directly (kinematics only, for tests).
  void SetShape(const std::vector<double>& q_rad, const std::vector<double>& phi_rad);
  void Step();
  // Disturbance: an external force and torque (world frame, at the link's frame origin) held for
  // `duration_s` from simulated time `t_s`; several may be queued.
  void AddDisturbance(int link, double t_s, double duration_s, const Eigen::Vector3d& force_N,
                      const Eigen::Vector3d& torque_Nm);

  double time() const { return data_->time; }
  Eigen::Vector3d BasePosition() const;
  Eigen::Matrix3d BaseRotation() const;
  Eigen::Vector3d SiteInBase(const std::string& site) const;  // site position in the baselink frame
  Eigen::Vector3d ImuAccel() const;
  Eigen::Vector3d ImuGyro() const;
  // Each joint servo's torque as a signed fraction of its stall torque (what the servo reports
  // as its load; the grasp is watched by it).
  std::vector<double> JointLoads() const;
  std::vector<double> JointAngles() const;
  std::vector<double> GimbalAngles() const;
  std::vector<double> Thrusts() const { return thrust_; }
  int FloorContacts() const;             // contacts between the robot and the ground plane now
  Eigen::Vector3d BaseVelocity() const;  // baselink linear velocity in world
  double MotorPower_W() const;           // electrical power estimate from thrust
  const mjModel* model() const { return model_; }
  // Switches the equality constraint `name` (a prop's hand) on or off; false when there is none.
  bool SetEqualityActive(const std::string& name, bool active);
  bool EqualityActive(const std::string& name) const;
  // Switches the weld `name` on, holding its two bodies in the pose they have relative to each
  // other now (no jump); false when there is no such weld.
  bool AttachWeld(const std::string& name);
  // The geoms of `body` collide with nothing from now on (a prop taken out of the scene).
  void DisableCollisions(int body);
  bool IsRobotBody(int body) const { return model_->body_rootid[body] == robot_root_body_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }
  std::vector<double> StateVector() const;  // qpos, qvel, act, time: for bit-exactness checks

 private:
  int Id(mjtObj type, const std::string& name) const;
  const model::RobotDescription& desc_;
  MotorModel motors_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::mt19937 rng_;
  std::vector<double> thrust_cmd_, thrust_, joint_target_, gimbal_target_;
  Perturbation perturbation_;
  std::vector<int> joint_qpos_, gimbal_qpos_, thrust_act_, joint_act_, gimbal_act_;
  int acc_adr_ = 0, gyro_adr_ = 0;
  int root_qpos_ = 0, root_dof_ = 0, robot_root_body_ = 0;
  struct Disturbance {
    int body;
    double t, duration;
    Eigen::Vector3d f, tau;
  };
  std::vector<Disturbance> disturbances_;
};

}  // namespace delta::sim
