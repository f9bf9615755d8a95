#pragma once
// Steps shared by the ground-manipulation scenarios (bringup/sim_manipulation.yaml): bring an end
// link onto the ground, switch to MANIPULATION, measure the end effector, turn the robot with the
// teleop yaw stick, send end-effector targets, and read the twin's props.
// Measured end effector: from the estimated CoG, baselink attitude and joints (model
// kinematics) at the IK's end-effector point (ik.ee_point, the guard arc's far end by default).
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "delta/ik/planar_chain.hpp"
#include "delta/model/kinematics.hpp"
#include "scenario/ground_mission.hpp"

namespace delta::tools {

// The bringup of the manipulation scenarios (sim_manipulation_container.yaml with opt.container).
std::string ManipulationBringup(const ScenarioOptions& opt);

// `opt` with its scene, or config/scenes/<file> when it names none.
ScenarioOptions WithScene(const ScenarioOptions& opt, const std::string& file);

// Rolls slowly until an end link carries the robot (the IK reaches with the other end link),
// then stops; false with the reason.
bool OntoAnEndLink(ScenarioSession& s, FlightRecorder& rec, std::string* why);

// The contact plane at the entry into manipulation (the IK's frame: origin the contact, x the
// heading, z up), turned by the yaw the robot has turned since.
struct ContactPlane {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  Eigen::Vector3d ToPlane(const Eigen::Vector3d& p_W) const;
};

// The standing robot's heading (the links' plane) from the state.
double StandingYaw(const msg::RobotState& st);
double StandingPitch(const msg::RobotState& st);

class ManipulationMission {
 public:
  explicit ManipulationMission(GroundRun& g, ik::EePoint point = ik::EePoint::kGuardEnd);
  // Arm, stand, roll onto an end link, MANIPULATION; false with the reason.
  bool Enter(std::string* why);
  // The robot has just entered MANIPULATION (another way than Enter): its contact plane and end
  // link from now on, measured and recorded from here.
  void Adopt();
  // Enter, then the prop `name` of the twin's scene; nullptr with the reason.
  const msg::PropSample* EnterAt(const std::string& name, std::string* why);
  // Ends the manipulation as an operator would: the end effector back to where it was at the
  // entry (1 cm out and up: the entry shape, the wheel, is a corner of the workspace),
  // LOCOMOTION, the standard joints, and down onto the frames; false with the reason. The
  // standing measurements end with LOCOMOTION. `up_m`: how far above the entry (more when the end
  // effector carries something under it).
  bool Leave(std::string* why, const std::function<bool(double)>& each = {}, double up_m = 0.01);
  // Where the end effector is in the world now.
  Eigen::Vector3d EndEffectorW();
  // The force the end effector exerts on the world now (N, world axes), estimated as the paper's
  // door figure does, from the board's thrust command and the measured shape and attitude
  // (model::EstimateExertedForce); NaN before an armed command or outside manipulation.
  Eigen::Vector3d ExertedForceW();
  // Turns the robot with the yaw stick (dead-man held, the end effector held) until its heading
  // is `yaw` (measured, within 3 mrad) or `timeout_s`; false with the reason.
  bool TurnTo(double yaw, double timeout_s, std::string* why);
  // Moves the end effector to `p_W` and runs until it is within `tol_m` of it (then `hold_s`
  // more) or `timeout_s`; `each(t)` every tick (false stops). False with the reason. The target
  // goes in the contact frame, at p_W's distance along the robot's measured heading and its
  // height: the IK's own heading may sit off the measured one by the yaw controller's error, and
  // what has to meet p_W is the real end effector (an operator looks at the robot, not at the
  // reference).
  bool MoveTo(const Eigen::Vector3d& p_W, double tol_m, double hold_s, double timeout_s, std::string* why,
              const std::function<bool(double)>& each = {});
  // Sends the position target of MoveTo without waiting; its id (ik_status().target_id answers).
  uint32_t SendTarget(const Eigen::Vector3d& p_W);
  // As an operator watching the robot: once the IK's command has arrived at the target sent,
  // every 0.5 s, the target is moved by 0.7 of the end effector's remaining error (at most 5 cm
  // in all), since the robot settles a little off its commands under its own weight and the
  // load (the IK's offset compensation works on the joints and the pitch, this on what is seen).
  // Call every tick after SendTarget/MoveTo's start with the same goal.
  void Steer(const Eigen::Vector3d& goal_W, double t);
  // The end effector's error from p_W in the robot's heading frame (ahead, left, up).
  Eigen::Vector3d ErrorInHeading(const Eigen::Vector3d& p_W);
  // One teleop sample (50 Hz is the client's rate; the mission ticks at 100 Hz).
  void Teleop(bool deadman, double linear_x, double yaw);
  // Runs `seconds`, pumping the recorder and calling `each(t)` (false stops early).
  void Run(double seconds, const std::function<bool(double)>& each = {});

  const ContactPlane& plane() const { return plane_; }
  int ee_link() const { return ee_; }
  // Measured while manipulating: the pitch's oscillation about its 1 s low-pass, the plane tilt.
  double max_pitch_osc_rad() const { return max_pitch_osc_; }
  double min_tilt_rad() const { return min_tilt_; }
  // RMS distance of the end effector from the target it was sent, over the holds of MoveTo.
  double ee_err_rms_m() const { return n_err_ ? std::sqrt(err_sq_ / n_err_) : NAN; }
  ScenarioSession& session() { return g_.session; }
  // The ground allocator's latest diagnostics (the attitude law's demand, the stage).
  const msg::AllocatorDiagnostics& ground_diagnostics() const { return g_.recorder.last_ground_diagnostics(); }
  int leave_reaims() const { return back_reaims_; }  // Leave's way back re-aimed after out-of-reach refusals
  // Empty while the robot stayed armed; else when and how the supervisor first disarmed it while
  // manipulating ("at 45.2 s: FS_ARM_OFF, MM_MANIPULATION: <its reason>"). A failsafe on the
  // ground stops the motors with an end link resting on the prop, so the plane's tilt alone does
  // not show it (door_open seeds 80, 113, 119, 127 at the door's stop).
  const std::string& lost() const { return lost_; }
  // The ground allocation's constraints while manipulating (up to Leave; the lying down after it
  // is no manipulation).
  const GroundConstraintStats& constraints() const {
    return constraints_at_leave_ ? *constraints_at_leave_ : g_.recorder.ground_constraints();
  }

 private:
  static constexpr int kBackRetries = 3;  // see MoveBackTowards
  void Observe(double t);
  // Leave's way back to the entry point, re-aimed closer to the end effector when out of reach.
  bool MoveBackTowards(Eigen::Vector3d back, std::string* why, const std::function<bool(double)>& each);
  GroundRun& g_;
  model::RobotDescription desc_;
  model::Kinematics kin_;
  Eigen::Vector2d ee_point_L_ = Eigen::Vector2d::Zero();
  ik::EePoint point_;
  ContactPlane plane_;
  int ee_ = -1;
  uint32_t target_id_ = 0;
  double pitch_lp_ = NAN, max_pitch_osc_ = 0.0, min_tilt_ = M_PI, last_t_ = NAN;
  double err_sq_ = 0.0;
  size_t n_err_ = 0;
  bool manipulating_ = false;
  int back_reaims_ = 0;
  std::string lost_;
  Eigen::Vector3d entry_W_ = Eigen::Vector3d::Zero();          // the end effector when manipulation began
  std::optional<GroundConstraintStats> constraints_at_leave_;  // set by Leave
  Eigen::Vector3d steer_goal_ = Eigen::Vector3d::Constant(NAN), steer_sent_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d steer_correction_ = Eigen::Vector3d::Zero();
  double steer_last_t_ = -1.0;
};

// The prop named `name` in the latest prop state; nullptr when the twin has none by that name.
const msg::PropSample* FindProp(const msg::PropState& s, const std::string& name);

// Accumulates what a prop did over the samples handed to it.
struct PropLog {
  std::string name;
  double max_travel_m = 0.0, max_force_N = 0.0, first_active_s = NAN;
  size_t samples = 0;
  void Add(const std::vector<msg::PropState>& samples, double t0_s);
};

// What every prop scenario reports (scenario, completed, failure, ee_err_rms_m,
// max_contact_force_N, max_pitch_osc_rad, min_plane_tilt_rad, stayed_standing,
// friction_in_cone) into g's metrics; whether the robot stood (plane within 0.2 rad of vertical)
// and the friction stayed inside the cone. A run that had not failed yet fails when the robot was
// disarmed while manipulating (mm.lost()): `ok` and `why` say so.
struct ManipulationOutcome {
  bool standing = false, in_cone = false;
};
ManipulationOutcome SetManipulationOutcome(GroundRun& g, const ManipulationMission& mm, const PropLog& prop, bool& ok,
                                           std::string& why);

}  // namespace delta::tools
