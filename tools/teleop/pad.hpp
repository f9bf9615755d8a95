#pragma once
// Game pads as the teleop client sees them: a layout (config/joystick/*.yaml) names which js
// axis and button is which control, and the pad's state is read through it, axes normalised as
// ROS joy does (up and left = +1, the deadzone cut and the rest rescaled to reach +-1).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <linux/joystick.h>

namespace delta::teleop {

enum class Axis { kLeftX, kLeftY, kRightX, kRightY, kDpadX, kDpadY };
enum class Button { kCross, kCircle, kSquare, kTriangle, kL1, kR1, kL2, kR2, kShare, kOptions, kPs };
inline constexpr int kAxisCount = 6, kButtonCount = 11;

struct PadLayout {
  std::string name, source;
  std::vector<std::string> match_names;  // device names (JSIOCGNAME) this layout is for
  int axes_count = 0, buttons_count = 0;
  double deadzone = 0.05;
  std::array<int, kAxisCount> axis{};
  std::array<int, kButtonCount> button{};
};

// One layout file; runtime::ConfigError naming the file and the key for anything wrong.
PadLayout LoadPadLayout(const std::string& path);
// Every *.yaml of `dir`, sorted by name.
std::vector<PadLayout> LoadPadLayouts(const std::string& dir);
// `requested` by its name when given; else the layout that lists the device's name; else the one
// with the device's axis and button counts. ConfigError saying what was looked for otherwise.
const PadLayout& ChooseLayout(const std::vector<PadLayout>& layouts, const std::string& requested,
                              const std::string& device_name, int axes, int buttons);

// ROS joy's normalisation of a raw js value (-32767..32767): sign flipped, |v| <= deadzone -> 0,
// the rest rescaled to reach +-1 at the ends, clamped (raw -32768 would give 1.00003).
double NormaliseAxis(int raw, double deadzone);

class PadState {
 public:
  // Raw values by js number. An axis's INIT value counts as centre until the axis first moves
  // (as ROS joy: a stick held at start-up does not move the robot); buttons take theirs.
  // Returns false for an event that is no axis or button event (garbage): ignored, counted.
  bool Apply(const js_event& e);
  void ReleaseAll();  // the pad is gone: centre every axis, release every button
  double Get(const PadLayout& l, Axis a) const;
  bool Pressed(const PadLayout& l, Button b) const;
  // Counts seen so far (the INIT burst reports every control once).
  int axes_seen() const { return axes_seen_; }
  int buttons_seen() const { return buttons_seen_; }
  uint64_t ignored() const { return ignored_; }
  uint32_t ButtonMask() const;  // bit i: js button i pressed

 private:
  std::array<int, 32> axes_{};
  std::array<bool, 32> moved_{};
  std::array<bool, 32> buttons_{};
  int axes_seen_ = 0, buttons_seen_ = 0;
  uint64_t ignored_ = 0;
};

}  // namespace delta::teleop
