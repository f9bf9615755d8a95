#pragma once
// Estimator component: the robot state from the board's IMU (prediction) and motion capture
// (correction at the measurement time, latency compensated by replay), the shape from the servo
// states, and the model: CoG position/velocity, CoG frame, baselink attitude, contact point.
//
// inputs:  imu (delta/imu, trigger), mocap (delta/mocap/pose), servos (delta/servo/states),
//          setpoint (delta/setpoint: desired baselink roll/pitch define the CoG frame)
// outputs: state (delta/robot_state), diagnostics (delta/estimator/diagnostics: innovations, spread; per mocap sample)
// params:  robot_description, mocap_latency_s, mocap_timeout_s, imu_timeout_s, gains.*
// Health: UNHEALTHY with the reason when mocap or IMU stop for longer than their timeouts.
#include <memory>

#include "delta/estimation/pose_filter.hpp"
#include "delta/model/kinematics.hpp"
#include "delta/runtime/component.hpp"

namespace delta::estimator {

class EstimatorComponent final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  void FillState(msg::RobotState& st);
  // The step's status line: unhealthy (why), and the filter's anomalies (each kind logged once).
  std::string Status(const runtime::TickContext& ctx, const std::string& unhealthy);
  runtime::InputPort<msg::ImuSample>* imu_ = nullptr;
  runtime::InputPort<msg::MocapPose>* mocap_ = nullptr;
  runtime::InputPort<msg::ServoStates>* servos_ = nullptr;
  runtime::InputPort<msg::PoseSetpoint>* setpoint_ = nullptr;
  runtime::OutputPort<msg::RobotState>* state_ = nullptr;
  runtime::OutputPort<msg::EstimatorDiagnostics>* diagnostics_ = nullptr;
  runtime::Param<std::string> robot_;
  runtime::Param<double> mocap_latency_s_, mocap_timeout_s_, imu_timeout_s_, gain_p_, gain_v_, gain_bias_, gain_att_;
  std::unique_ptr<model::RobotDescription> desc_;
  std::unique_ptr<model::Kinematics> kin_;          // at the commanded roll and pitch (the controllers' CoG frame)
  std::unique_ptr<model::Kinematics> kin_gravity_;  // at the measured roll and pitch (the contact point)
  std::unique_ptr<estimation::PoseFilter> filter_;
  Eigen::VectorXd q_, phi_;
  runtime::Time last_mocap_{}, last_imu_{};
  bool seen_mocap_ = false, seen_imu_ = false;
  int64_t last_imu_stamp_ns_ = 0;
  uint32_t mocap_samples_ = 0, imu_samples_ = 0;
  estimation::FilterAnomalies reported_;
};

}  // namespace delta::estimator
