#pragma once
// Records a flight scenario from the streams its session hands out: estimated CoG state against
// the mission's reference, board commands (thrust, vectoring, joints, power), allocator solve
// times, per-hop chain latency. Errors are accumulated only while recording is on.
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "delta/runtime/stats.hpp"
#include "scenario/envelope_monitor.hpp"
#include "scenario/scenario_session.hpp"

namespace delta::tools {

struct Reference {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

struct TrackingStats {
  Eigen::Vector3d pos_rms = Eigen::Vector3d::Constant(NAN), pos_max = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d att_rms = Eigen::Vector3d::Constant(NAN), att_max = Eigen::Vector3d::Constant(NAN);
  double max_thrust_N = 0.0;      // while recording
  double max_thrust_run_N = 0.0;  // over the whole run (take-off included)
  double mean_power_W = NAN;      // while recording
  double recorded_s = 0.0;
  size_t samples = 0;
};

// A change of the board command's source to an allocator, and the largest per-command thrust
// step of any rotor in the second after it.
struct HandOver {
  delta_msg_AllocatorId from = delta_msg_ALLOC_NONE, to = delta_msg_ALLOC_NONE;
  double t_s = 0.0;
  double max_step_N = 0.0;
};

// What the ground allocator's diagnostics said about the commands that reached the board.
struct GroundConstraintStats {
  size_t samples = 0;
  double max_friction_ratio = 0.0, friction_mu = 0.0, max_violation = 0.0;
  std::string last_fallback;  // the allocator's reason for its last result not from the exact solver
};

// The ground allocator's solves while the flight allocator drove the board.
struct IdleSolveStats {
  size_t solves = 0;
  double solve_ms = 0.0;  // their solve time, summed
};

class FlightRecorder {
 public:
  FlightRecorder(ScenarioSession& s, const std::string& csv_path);
  // The reference the state is compared with from now on (the mission knows it).
  void SetReference(const Reference& r) { ref_ = r; }
  void Record(bool on) { recording_ = on; }
  // Takes the session's streams; `t_s` is the mission clock for the CSV.
  void Pump(double t_s);
  double last_mocap_s() const { return last_mocap_s_; }  // mission time of the last Pump that saw mocap
  TrackingStats Stats() const;
  void FlushCsv() { csv_.flush(); }
  double allocation_p99_us() const { return solve_us_.total() ? solve_us_.Quantile(0.99) : NAN; }
  double allocation_mean_us() const { return solve_us_.total() ? solve_us_.mean() : NAN; }
  size_t fallbacks() const { return fallbacks_; }      // active allocator's results not from the exact solver
  size_t allocations() const { return allocations_; }  // active allocator's results, all stages
  size_t eased() const { return eased_; }              // of them, ground commands meeting part of the torque
  // Where the chain latency goes: IMU stamp -> publication of the state (estimator), of the flight
  // command (allocator) and of the board command (supervisor), p50 and p99 in us.
  Eigen::Vector3d chain_hops_us(double q) const;
  const std::vector<HandOver>& handovers() const { return handovers_; }
  const GroundConstraintStats& ground_constraints() const { return ground_; }
  const IdleSolveStats& ground_in_flight() const { return ground_in_flight_; }
  const EnvelopeStats& envelope() const { return envelope_.stats(); }
  const msg::ActuatorCommand& last_command() const { return last_cmd_; }  // the board's latest
  // The ground allocator's latest diagnostics while it drove the board (zeros before).
  const msg::AllocatorDiagnostics& last_ground_diagnostics() const { return last_ground_; }

 private:
  // The allocators' diagnostics: solve times and fallbacks of the one driving the board.
  void TakeDiagnostics(const std::vector<msg::AllocatorDiagnostics>& diagnostics);

  ScenarioSession& session_;
  model::RobotDescription desc_;
  EnvelopeMonitor envelope_;
  runtime::SampleWindow hop_state_us_{1 << 14}, hop_flight_us_{1 << 14}, hop_board_us_{1 << 14};
  int64_t last_board_stamp_ = 0;
  double last_mocap_s_ = -1.0;
  std::ofstream csv_;
  Reference ref_;
  bool recording_ = false;
  Eigen::Vector3d sq_p_ = Eigen::Vector3d::Zero(), sq_a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_p_ = Eigen::Vector3d::Zero(), max_a_ = Eigen::Vector3d::Zero();
  size_t n_ = 0, n_power_ = 0, fallbacks_ = 0, allocations_ = 0, eased_ = 0;
  double power_sum_ = 0.0, max_thrust_ = 0.0, max_thrust_rec_ = 0.0, t_first_ = NAN, t_last_ = NAN;
  msg::ActuatorCommand last_cmd_{};
  bool have_cmd_ = false;
  std::vector<HandOver> handovers_;
  GroundConstraintStats ground_;
  msg::AllocatorDiagnostics last_ground_{};
  IdleSolveStats ground_in_flight_;
  runtime::SampleWindow solve_us_{1 << 16};
};

}  // namespace delta::tools
