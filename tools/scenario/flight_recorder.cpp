#include "scenario/flight_recorder.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "delta/model/rotor_power.hpp"
#include "delta/runtime/error.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

// Roll, pitch, yaw (ZYX) of the CoG frame.
Eigen::Vector3d Rpy(const double* q_wxyz) {
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]).normalized().toRotationMatrix();
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}

double WrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

// The supervisor's take-off height in every bringup the scenarios use (its default).
constexpr double kTakeoffHeightM = 0.8;

FlightRecorder::FlightRecorder(ScenarioSession& s, const std::string& csv_path)
    : session_(s),
      desc_(model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml")),
      envelope_(desc_, kTakeoffHeightM),
      csv_(csv_path) {
  if (!csv_) throw runtime::ConfigError("cannot write '" + csv_path + "'");
  csv_ << "t_s,recording,ref_x,ref_y,ref_z,x_m,y_m,z_m,err_x,err_y,err_z,roll_rad,pitch_rad,yaw_rad,ref_yaw,"
          "thrust1_N,thrust2_N,thrust3_N,phi1_rad,phi2_rad,phi3_rad,q1_rad,q2_rad,power_W,vx_mps,vy_mps,vz_mps,flight_"
          "state\n";
}

void FlightRecorder::TakeDiagnostics(const std::vector<msg::AllocatorDiagnostics>& diagnostics) {
  for (const auto& d : diagnostics) {
    // The ground allocator solving while the flight allocator drives the board: work for nothing
    // on the onboard PC (it idles in flight; counted so that a run shows it).
    if (d.allocator == delta_msg_ALLOC_GROUND && last_cmd_.allocator == delta_msg_ALLOC_FLIGHT &&
        d.stage != delta_msg_STAGE_NONE) {
      ++ground_in_flight_.solves;
      ground_in_flight_.solve_ms += d.solve_time_us * 1e-3;
    }
    // Only the allocator that drives the board: the idle one may fail on a state it is not for.
    if (d.allocator != last_cmd_.allocator) continue;
    solve_us_.Add(d.solve_time_us);
    ++allocations_;
    if (d.allocator == delta_msg_ALLOC_GROUND) {
      last_ground_ = d;
      ground_.samples++;
      ground_.max_friction_ratio = std::max(ground_.max_friction_ratio, d.friction_ratio);
      ground_.friction_mu = d.friction_mu;
      ground_.max_violation = std::max(ground_.max_violation, d.max_violation);
      if (d.infeasible || d.stage != delta_msg_STAGE_FAST) ground_.last_fallback = d.stage_reason;
    }
    // NONE is the allocator's safe value before its inputs are valid, not a solver fallback.
    if (d.stage != delta_msg_STAGE_FAST && d.stage != delta_msg_STAGE_NONE) ++fallbacks_;
    if (d.stage == delta_msg_STAGE_EASED) ++eased_;
  }
}

void FlightRecorder::Pump(double t) {
  const Inbox in = session_.TakeStreams();
  envelope_.OnMode(t, session_.mode());
  if (in.mocap_samples > 0) last_mocap_s_ = t;
  auto hop = [](runtime::SampleWindow& w, const msg::Header& h) {
    if (h.sample_stamp_ns > 0 && h.stamp_ns >= h.sample_stamp_ns)
      w.Add(static_cast<double>(h.stamp_ns - h.sample_stamp_ns) * 1e-3);
  };
  for (const auto& f : in.flight) hop(hop_flight_us_, f.header);
  for (const auto& c : in.board) {
    if (have_cmd_ && c.allocator != last_cmd_.allocator &&
        (c.allocator == delta_msg_ALLOC_FLIGHT || c.allocator == delta_msg_ALLOC_GROUND)) {
      handovers_.push_back({last_cmd_.allocator, c.allocator, t, 0.0});
    }
    if (have_cmd_ && !handovers_.empty() && t - handovers_.back().t_s <= 1.0) {
      for (int i = 0; i < c.rotor_count; ++i) {
        const double before = last_cmd_.armed ? last_cmd_.thrust_N[i] : 0.0, now = c.armed ? c.thrust_N[i] : 0.0;
        handovers_.back().max_step_N = std::max(handovers_.back().max_step_N, std::abs(now - before));
      }
    }
    have_cmd_ = true;
    last_cmd_ = c;
    envelope_.OnBoardCommand(c);
    if (c.allocator == delta_msg_ALLOC_FLIGHT && c.header.sample_stamp_ns != last_board_stamp_)
      hop(hop_board_us_, c.header);
    last_board_stamp_ = c.header.sample_stamp_ns;
    double power = 0;
    for (int i = 0; i < c.rotor_count; ++i) {
      max_thrust_ = std::max(max_thrust_, c.thrust_N[i]);
      if (recording_) max_thrust_rec_ = std::max(max_thrust_rec_, c.thrust_N[i]);
      if (c.armed) power += model::RotorPower_W(c.thrust_N[i]);
    }
    if (recording_) {
      power_sum_ += power;
      ++n_power_;
    }
  }
  TakeDiagnostics(in.diagnostics);
  for (const auto& s : in.states) {
    hop(hop_state_us_, s.header);
    envelope_.OnState(t, s);
    if (!s.valid) continue;
    const Eigen::Vector3d p(s.p_WC_m[0], s.p_WC_m[1], s.p_WC_m[2]);
    const Eigen::Vector3d e = p - ref_.p;
    Eigen::Vector3d rpy = Rpy(s.q_WC);
    Eigen::Vector3d ea(rpy.x(), rpy.y(), WrapPi(rpy.z() - ref_.yaw));
    if (recording_) {
      sq_p_ += e.cwiseAbs2();
      sq_a_ += ea.cwiseAbs2();
      max_p_ = max_p_.cwiseMax(e.cwiseAbs());
      max_a_ = max_a_.cwiseMax(ea.cwiseAbs());
      ++n_;
      if (std::isnan(t_first_)) t_first_ = t;
      t_last_ = t;
    }
    double power = 0;
    for (int i = 0; i < last_cmd_.rotor_count; ++i)
      power += last_cmd_.armed ? model::RotorPower_W(last_cmd_.thrust_N[i]) : 0.0;
    csv_ << t << "," << recording_ << "," << ref_.p.x() << "," << ref_.p.y() << "," << ref_.p.z() << "," << p.x() << ","
         << p.y() << "," << p.z() << "," << e.x() << "," << e.y() << "," << e.z() << "," << rpy.x() << "," << rpy.y()
         << "," << rpy.z() << "," << ref_.yaw;
    for (int i = 0; i < 3; ++i) csv_ << "," << last_cmd_.thrust_N[i];
    for (int i = 0; i < 3; ++i) csv_ << "," << s.gimbal_angle_rad[i];
    for (int j = 0; j < 2; ++j) csv_ << "," << s.joint_angle_rad[j];
    csv_ << "," << power << "," << s.v_WC_mps[0] << "," << s.v_WC_mps[1] << "," << s.v_WC_mps[2] << ","
         << static_cast<int>(session_.mode().flight_state) << "\n";
  }
}

Eigen::Vector3d FlightRecorder::chain_hops_us(double q) const {
  auto at = [q](const runtime::SampleWindow& w) { return w.total() ? w.Quantile(q) : NAN; };
  return {at(hop_state_us_), at(hop_flight_us_), at(hop_board_us_)};
}

TrackingStats FlightRecorder::Stats() const {
  TrackingStats t;
  t.max_thrust_N = max_thrust_rec_;
  t.max_thrust_run_N = max_thrust_;
  t.samples = n_;
  if (n_ == 0) return t;
  const double n = static_cast<double>(n_);
  t.pos_rms = (sq_p_ / n).cwiseSqrt();
  t.att_rms = (sq_a_ / n).cwiseSqrt();
  t.pos_max = max_p_;
  t.att_max = max_a_;
  t.mean_power_W = n_power_ ? power_sum_ / static_cast<double>(n_power_) : NAN;
  t.recorded_s = t_last_ - t_first_;
  return t;
}

}  // namespace delta::tools
