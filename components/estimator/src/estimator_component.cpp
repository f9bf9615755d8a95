#include "delta/estimator/estimator_component.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "delta/estimation/cog_state.hpp"

namespace delta::estimator {

using namespace std::chrono_literals;

void EstimatorComponent::Declare(runtime::Declarations& d) {
  imu_ = &d.Input<msg::ImuSample>("imu", msg::topic::kImu, {.required = false, .queue = 32});
  mocap_ = &d.Input<msg::MocapPose>("mocap", msg::topic::kMocapPose, {.required = false, .queue = 8});
  servos_ = &d.Input<msg::ServoStates>("servos", msg::topic::kServoStates, {.required = false});
  setpoint_ = &d.Input<msg::PoseSetpoint>("setpoint", msg::topic::kSetpoint, {.required = false, .max_age = 1s});
  state_ = &d.Output<msg::RobotState>("state", msg::topic::kRobotState);
  diagnostics_ = &d.Output<msg::EstimatorDiagnostics>("diagnostics", msg::topic::kEstimatorDiagnostics);
  robot_ =
      d.Parameter<std::string>("robot_description", DELTA_DEFAULT_ROBOT, {.description = "robot description YAML"});
  mocap_latency_s_ = d.Parameter<double>(
      "mocap_latency_s", 0.010,
      {.unit = "s", .min = 0.0, .max = 0.4, .description = "motion capture latency (measured per system)"});
  mocap_timeout_s_ =
      d.Parameter<double>("mocap_timeout_s", 0.5,
                          {.unit = "s", .min = 0.05, .max = 5.0, .description = "unhealthy without mocap this long"});
  imu_timeout_s_ = d.Parameter<double>(
      "imu_timeout_s", 0.5, {.unit = "s", .min = 0.01, .max = 5.0, .description = "unhealthy without IMU this long"});
  gain_p_ =
      d.Parameter<double>("gains.position", 0.25,
                          {.min = 0.0, .max = 1.0, .description = "share of the position innovation per mocap sample"});
  gain_v_ = d.Parameter<double>("gains.velocity", 20.0,
                                {.unit = "1/s^2", .min = 0.0, .max = 100.0, .description = "velocity correction"});
  gain_bias_ =
      d.Parameter<double>("gains.accel_bias", 20.0,
                          {.unit = "1/s^3", .min = 0.0, .max = 100.0, .description = "accelerometer bias correction"});
  gain_att_ =
      d.Parameter<double>("gains.attitude", 0.02,
                          {.min = 0.0, .max = 1.0, .description = "share of the attitude innovation per mocap sample"});
  // On every IMU sample; the period is only a watchdog (IMU timeout detection), well above the IMU
  // period so that it never races the next sample.
  d.Step("estimate", [this](const runtime::TickContext& c) { return Tick(c); },
         {.period = 25ms, .trigger_input = "imu"});
}

void EstimatorComponent::Configure() {
  desc_ = std::make_unique<model::RobotDescription>(model::LoadRobotDescription(robot_()));
  kin_ = std::make_unique<model::Kinematics>(*desc_);
  kin_gravity_ = std::make_unique<model::Kinematics>(*desc_);
  filter_ = std::make_unique<estimation::PoseFilter>(
      estimation::PoseFilterGains{gain_p_(), gain_v_(), gain_bias_(), gain_att_(), desc_->gravity_mps2});
  q_ = desc_->standard_joint_angles_rad;
  phi_ = Eigen::VectorXd::Zero(desc_->link_count());
}

runtime::StepStatus EstimatorComponent::Tick(const runtime::TickContext& ctx) {
  // Measurements in time order: mocap first (its samples are older by the latency), then IMU.
  bool corrected = false;
  for (const auto& m : mocap_->received()) {
    if (!m.tracking_valid) continue;
    corrected = true;
    ++mocap_samples_;
    seen_mocap_ = true;
    last_mocap_ = ctx.now;
    const runtime::Time t_meas{ctx.now.ns - static_cast<int64_t>(mocap_latency_s_() * 1e9)};
    filter_->Correct(t_meas, Eigen::Vector3d(m.p_WB_m[0], m.p_WB_m[1], m.p_WB_m[2]),
                     Eigen::Quaterniond(m.q_WB[0], m.q_WB[1], m.q_WB[2], m.q_WB[3]));
  }
  for (const auto& s : imu_->received()) {
    seen_imu_ = true;
    ++imu_samples_;
    last_imu_ = ctx.now;
    last_imu_stamp_ns_ = s.header.sample_stamp_ns ? s.header.sample_stamp_ns : ctx.now.ns;
    filter_->Predict(runtime::Time{last_imu_stamp_ns_}, Eigen::Vector3d(s.acc_mps2[0], s.acc_mps2[1], s.acc_mps2[2]),
                     Eigen::Vector3d(s.gyro_radps[0], s.gyro_radps[1], s.gyro_radps[2]));
  }
  if (servos_->has_value()) {
    const auto& sv = servos_->value();
    for (int i = 0; i < sv.count; ++i) {
      const auto& o = sv.servos[i];
      if (o.kind == delta_msg_SERVO_JOINT && o.link < q_.size()) q_[o.link] = o.angle_rad;
      if (o.kind == delta_msg_SERVO_GIMBAL && o.link < phi_.size()) phi_[o.link] = o.angle_rad;
    }
  }
  double roll_des = 0, pitch_des = 0;
  if (setpoint_->valid(ctx.now) && setpoint_->value().baselink_rpy_valid) {
    roll_des = setpoint_->value().rpy_WB_rad[0];
    pitch_des = setpoint_->value().rpy_WB_rad[1];
  }
  model::ComputeKinematics(*desc_, *kin_, q_, phi_, roll_des, pitch_des);
  msg::RobotState st{};
  // The state is that of the newest IMU sample: its stamp travels down the control chain, so that
  // the bridge can measure IMU-to-command latency.
  st.header.sample_stamp_ns = seen_imu_ ? last_imu_stamp_ns_ : ctx.now.ns;
  std::string why;
  if (!seen_imu_ || ctx.now - last_imu_ > runtime::FromSeconds(imu_timeout_s_()))
    why = seen_imu_ ? "IMU timeout" : "no IMU yet";
  if (!seen_mocap_ || ctx.now - last_mocap_ > runtime::FromSeconds(mocap_timeout_s_()))
    why += std::string(why.empty() ? "" : ", ") + (seen_mocap_ ? "mocap timeout" : "no mocap yet");
  st.valid = filter_->initialised() && why.empty();
  st.health = why.empty() ? delta_msg_EST_OK : delta_msg_EST_UNHEALTHY;
  std::snprintf(st.health_reason, sizeof st.health_reason, "%s", why.c_str());
  FillState(st);
  state_->Publish(st);
  if (corrected) {
    msg::EstimatorDiagnostics dg{};
    dg.header.sample_stamp_ns = st.header.sample_stamp_ns;
    for (int k = 0; k < 3; ++k) {
      dg.position_innovation_m[k] = filter_->last_position_innovation()[k];
      dg.position_std_m[k] = st.position_std_m[k];
      dg.attitude_std_rad[k] = st.attitude_std_rad[k];
    }
    dg.attitude_innovation_rad = filter_->last_attitude_innovation();
    dg.mocap_latency_s = mocap_latency_s_();
    dg.mocap_samples = mocap_samples_;
    dg.imu_samples = imu_samples_;
    diagnostics_->Publish(dg);
  }
  return runtime::StepStatus::Ok(Status(ctx, why));
}

// The filter's estimate as the robot state: the CoG frame, the baselink attitude, the shape and
// the contact point.
void EstimatorComponent::FillState(msg::RobotState& st) {
  const auto& x = filter_->estimate();
  const estimation::CogState cog = estimation::CogStateFromBaselink(x, *kin_);
  for (int k = 0; k < 3; ++k) {
    st.p_WC_m[k] = cog.p_WC[k];
    st.v_WC_mps[k] = cog.v_WC[k];
    st.w_WC_C_radps[k] = cog.w_C[k];
    st.position_std_m[k] = 0.001 + std::abs(filter_->last_position_innovation()[k]);
    st.attitude_std_rad[k] = 0.002 + filter_->last_attitude_innovation();
  }
  st.q_WC[0] = cog.q_WC.w();
  st.q_WC[1] = cog.q_WC.x();
  st.q_WC[2] = cog.q_WC.y();
  st.q_WC[3] = cog.q_WC.z();
  st.q_WB[0] = x.q_WB.w();
  st.q_WB[1] = x.q_WB.x();
  st.q_WB[2] = x.q_WB.y();
  st.q_WB[3] = x.q_WB.z();
  // ZYX roll, pitch, yaw by atan2: Eigen's eulerAngles() keeps its first angle in [0, pi] and
  // flips the set (roll 0.13 read as -3.01 with yaw pi), which the VERTICAL/STANDING switch reads.
  const Eigen::Matrix3d R_WB = x.q_WB.toRotationMatrix();
  const Eigen::Vector3d rpy = model::RpyFromRotation(R_WB);
  for (int k = 0; k < 3; ++k) st.rpy_WB_rad[k] = rpy[k];
  st.joint_count = static_cast<uint8_t>(q_.size());
  for (int j = 0; j < q_.size(); ++j) st.joint_angle_rad[j] = q_[j];
  st.gimbal_count = static_cast<uint8_t>(phi_.size());
  for (int i = 0; i < phi_.size(); ++i) st.gimbal_angle_rad[i] = phi_[i];
  // The contact point in the gravity-aligned CoG frame of the current attitude.
  const estimation::WorldContact c = estimation::ContactInWorld(*desc_, *kin_gravity_, q_, phi_, R_WB, cog.p_WC);
  st.contact_valid = c.point.valid;
  for (int k = 0; k < 3; ++k) st.p_WContact_m[k] = c.p_W[k];
  st.contact_link = static_cast<uint8_t>(std::max(0, c.point.link));
  st.contact_arc_angle_rad = c.point.arc_angle_rad;
}

std::string EstimatorComponent::Status(const runtime::TickContext& ctx, const std::string& unhealthy) {
  // The filter's anomalies, each kind said in the log when it first happens and counted here.
  const estimation::FilterAnomalies& a = filter_->anomalies();
  if (ctx.log && a.imu_not_after_previous > reported_.imu_not_after_previous && reported_.imu_not_after_previous == 0)
    ctx.log->warn("IMU sample stamped at or before the previous one: not integrated (counted in the status)");
  if (ctx.log && a.imu_gaps > reported_.imu_gaps)
    ctx.log->warn("IMU gap of more than 200 ms: integration restarted, the next mocap sample taken as it is");
  reported_ = a;
  std::string s = unhealthy.empty() ? "" : "unhealthy: " + unhealthy;
  if (a.imu_not_after_previous > 0 || a.imu_gaps > 0) {
    s += (s.empty() ? "" : "; ") + std::to_string(a.imu_not_after_previous) +
         " IMU sample(s) not after the previous, " + std::to_string(a.imu_gaps) + " IMU gap(s)";
  }
  return s;
}

}  // namespace delta::estimator
