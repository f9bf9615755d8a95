#pragma once
// The steps of the integrated transport (transport_scenario.cpp, the paper's section VI-C): on
// the ground to the tool and onto the magnet, into the air with it, and to the person's hand.
// Each step is a phase of the mission's timer (phase_timer.hpp); the mission measures the tool
// (the twin's prop: on the magnet, in the hand), the magnet's point from the estimate, and the
// rotors' total thrust on the ground and in flight.
#include <string>

#include <Eigen/Core>

#include "delta/model/kinematics.hpp"
#include "scenario/manipulation_mission.hpp"
#include "scenario/reference_stream.hpp"

namespace delta::tools {

// What the mission knows of the tool and the hand from the twin's scene: their places are read
// from the props once the twin runs (the scene may be relative to the start pose).
struct TransportTarget {
  double tool_height_m = 0.02;  // its thickness, lying flat
  double tool_mass_kg = 0.1;    // given with the magnet's on (the operator knows the tool)
};
// Throws ConfigError when the scene has no tool.
TransportTarget ReadTransportScene(const std::string& scene_path);

class TransportMission {
 public:
  TransportMission(GroundRun& g, const TransportTarget& target);

  // Stand up and roll towards the tool until the end link without the magnet carries the robot
  // and the tool lies within the other's reach ahead; false with the reason.
  bool RollToTool(std::string* why);
  // MANIPULATION, the magnet on, the end effector onto the tool until the magnet picks it up.
  bool PickUp(std::string* why);
  // Back to the entry shape (the tool under the end effector clear of the floor), LOCOMOTION, the
  // standard joints, down onto the frames.
  bool Down(std::string* why) {
    return mm_.Leave(
        why, [this](double t) { return Observe(t), true; }, target_.tool_height_m + 0.025);
  }
  // fly: the ground allocator hands over to the flight allocator, hover.
  bool TakeOff(std::string* why);
  // Fly towards the hand while the joints open, then put the magnet's point on the hand.
  bool FlyToHand(std::string* why);
  // Hand over once the magnet's point has been within 0.15 m of the hand for 1 s: the magnet off
  // (hand-over), and the hand has the tool.
  bool HandOver(std::string* why);
  // Back away from the ladder, down to the take-off height, land.
  bool BackAwayAndLand(std::string* why);

  // After a failed phase: landed in the air, or down on the frames from standing; disarmed either
  // way (the magnet keeps what it holds). `how` says where it ended.
  bool EndSafe(std::string* how);

  // The magnet's point in the world from the estimate.
  Eigen::Vector3d MagnetPointW();
  double handover_height_m() const { return handover_height_m_; }
  double rolled_m() const { return rolled_m_; }
  double handover_distance_m() const { return handover_distance_m_; }
  // The tool on the magnet at every prop sample from the pick-up to the hand-over.
  bool attached_until_handover() const { return attached_at_s_ >= 0 && !dropped_; }
  bool force_landed() const { return force_landed_; }
  double mean_ground_thrust_N() const { return ground_n_ ? ground_thrust_ / ground_n_ : NAN; }
  double mean_flight_thrust_N() const { return flight_n_ ? flight_thrust_ / flight_n_ : NAN; }
  double touchdown_speed_mps() const { return touchdown_speed_; }
  ManipulationMission& manipulation() { return mm_; }

 private:
  void Observe(double t);
  void Run(double seconds, const std::function<bool(double)>& each);
  const msg::PropSample* Tool();
  // Where the CoG goes, and the yaw, for the magnet's point of the joints now to be at `point_W`,
  // the point facing along `heading` (the robot on the near side).
  Reference PoseForMagnetAt(const Eigen::Vector3d& point_W, double heading);

  GroundRun& g_;
  TransportTarget target_;
  model::RobotDescription desc_;
  model::Kinematics kin_;
  ManipulationMission mm_;
  ReferenceStream stream_;
  Eigen::Vector3d hand_W_ = Eigen::Vector3d::Constant(NAN);
  double attached_at_s_ = -1.0, rolled_m_ = NAN, handover_height_m_ = NAN, handover_distance_m_ = NAN;
  bool dropped_ = false, handing_over_ = false, force_landed_ = false;
  double ground_thrust_ = 0.0, flight_thrust_ = 0.0, touchdown_speed_ = NAN, last_vz_ = 0.0;
  size_t ground_n_ = 0, flight_n_ = 0;
  delta_msg_FlightState last_fs_ = delta_msg_FS_ARM_OFF;
};

}  // namespace delta::tools
