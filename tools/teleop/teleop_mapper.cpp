#include "teleop_mapper.hpp"

namespace delta::teleop {

const char* RequestName(PadRequest r) {
  switch (r) {
    case PadRequest::kArm:
      return "arm";
    case PadRequest::kTakeoff:
      return "takeoff";
    case PadRequest::kLand:
      return "land";
    case PadRequest::kForceLand:
      return "force-land";
    case PadRequest::kHalt:
      return "halt";
    case PadRequest::kStand:
      return "stand";
    case PadRequest::kDown:
      return "down";
    case PadRequest::kFly:
      return "fly";
    case PadRequest::kManipulation:
      return "manipulation";
    case PadRequest::kLocomotion:
      return "locomotion";
    case PadRequest::kGrasp:
      return "grasp";
    case PadRequest::kRelease:
      return "release";
  }
  return "?";
}

void TeleopMapper::Reset() {
  was_.clear();
  share_since_.reset();
  halted_ = false;
}

TeleopFrame TeleopMapper::Map(const PadState& pad, const PadLayout& l, double now_s) {
  auto on = [&](Button b) { return pad.Pressed(l, b); };
  const double dx = pad.Get(l, Axis::kDpadX), dy = pad.Get(l, Axis::kDpadY);  // left +1, up +1
  const bool left = dx > 0.5, right = dx<-0.5, up = dy> 0.5, down = dy < -0.5;
  const bool l1 = on(Button::kL1), r1 = on(Button::kR1);
  TeleopFrame f;
  f.deadman = l1 || r1;
  if (f.deadman) {
    // Manipulation moves the end effector in the links' plane: no lateral stick.
    f.linear = Eigen::Vector3d(pad.Get(l, Axis::kLeftY), r1 && !l1 ? 0.0 : pad.Get(l, Axis::kLeftX),
                               pad.Get(l, Axis::kRightY));
    f.yaw = pad.Get(l, Axis::kRightX);
  }
  const bool share = on(Button::kShare);
  if (!share) share_since_.reset(), halted_ = false;
  if (share && !share_since_) share_since_ = now_s;
  const bool hold_halt = share && !halted_ && now_s - *share_since_ >= 1.0;
  const std::vector<std::pair<PadRequest, bool>> chords = {
      {PadRequest::kArm, on(Button::kOptions) && !l1},
      {PadRequest::kTakeoff, left && on(Button::kCircle) && !l1},
      {PadRequest::kLand, right && on(Button::kSquare) && !l1},
      {PadRequest::kForceLand, share},
      {PadRequest::kHalt, hold_halt},
      {PadRequest::kStand, l1 && up},
      {PadRequest::kDown, l1 && down},
      {PadRequest::kFly, l1 && left},
      {PadRequest::kManipulation, on(Button::kR2) && !on(Button::kL2)},
      {PadRequest::kLocomotion, on(Button::kL2) && !on(Button::kR2)},
      {PadRequest::kGrasp, down && on(Button::kCross) && !l1},
      {PadRequest::kRelease, up && on(Button::kTriangle) && !l1},
  };
  was_.resize(chords.size(), false);
  for (size_t i = 0; i < chords.size(); ++i) {
    if (chords[i].second && !was_[i]) f.requests.push_back(chords[i].first);
    was_[i] = chords[i].second;
  }
  if (hold_halt) halted_ = true;
  return f;
}

}  // namespace delta::teleop
