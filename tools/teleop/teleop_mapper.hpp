#pragma once
// What the operator's pad means (the original's safety on the ground, jsk's chords in the air):
//   L1 held: locomotion/flight sticks live; R1 held: manipulation sticks live. Either is the
//   dead-man: no motion without one, and releasing it holds the target.
//   Sticks: left vertical = forward (x), left horizontal = left (y, flight only), right vertical
//   = up (z), right horizontal = yaw; normalised -1..1. Standing or rolling on the frames (L1):
//   left vertical rolls, right horizontal steers (the supervisor's teleop.roll_*_rate).
//   OPTIONS: arm.  d-pad left + circle: take-off.  d-pad right + square: land.  SHARE: force-land;
//   held 1 s: halt.  L1 + d-pad up: stand; L1 + d-pad down: down; L1 + d-pad left: fly.
//   R2: manipulation; L2: locomotion.
//   d-pad down + cross: grasp (the client's configured width and mass); d-pad up + triangle:
//   release.
// Each request fires once when its chord closes (a rising edge), never while it is held.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pad.hpp"

namespace delta::teleop {

enum class PadRequest {
  kArm,
  kTakeoff,
  kLand,
  kForceLand,
  kHalt,
  kStand,
  kDown,
  kFly,
  kManipulation,
  kLocomotion,
  kGrasp,
  kRelease
};
const char* RequestName(PadRequest r);

struct TeleopFrame {
  bool deadman = false;
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();  // x forward, y left, z up
  double yaw = 0.0;
  std::vector<PadRequest> requests;  // closed this tick
};

class TeleopMapper {
 public:
  // `now_s`: the client's clock, for the SHARE hold.
  TeleopFrame Map(const PadState& pad, const PadLayout& layout, double now_s);
  void Reset();  // the pad is gone: nothing is held

 private:
  std::vector<bool> was_;  // per request, whether its chord was closed last tick
  std::optional<double> share_since_;
  bool halted_ = false;
};

}  // namespace delta::teleop
