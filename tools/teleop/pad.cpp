#include "pad.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "delta/core/error.hpp"
#include "delta/core/yaml_file.hpp"

namespace delta::teleop {

namespace {

constexpr std::array<const char*, kAxisCount> kAxisNames = {"left_x",  "left_y", "right_x",
                                                            "right_y", "dpad_x", "dpad_y"};
constexpr std::array<const char*, kButtonCount> kButtonNames = {"cross", "circle", "square", "triangle", "l1", "r1",
                                                                "l2",    "r2",     "share",  "options",  "ps"};

template <size_t N>
std::array<int, N> Indices(const YAML::Node& node, const std::array<const char*, N>& names, int count,
                           const std::string& where) {
  if (!node || !node.IsMap()) throw core::ConfigError(where + ": a map of control names to js numbers is required");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::find_if(names.begin(), names.end(), [&](const char* n) { return key == n; }) == names.end())
      throw core::ConfigError(where + "." + key + ": unknown control");
  }
  std::array<int, N> out{};
  for (size_t i = 0; i < N; ++i) {
    const YAML::Node v = node[names[i]];
    if (!v) throw core::ConfigError(where + "." + names[i] + ": missing");
    out[i] = v.as<int>();
    if (out[i] < 0 || out[i] >= count)
      throw core::ConfigError(where + "." + names[i] + ": " + std::to_string(out[i]) + " outside 0.." +
                              std::to_string(count - 1));
  }
  return out;
}

}  // namespace

PadLayout LoadPadLayout(const std::string& path) {
  const YAML::Node y = core::LoadYamlFile(path, "joystick layout");
  PadLayout l;
  l.source = path;
  try {
    l.name = y["name"].as<std::string>();
    if (y["match_names"]) l.match_names = y["match_names"].as<std::vector<std::string>>();
    l.axes_count = y["axes_count"].as<int>();
    l.buttons_count = y["buttons_count"].as<int>();
    l.deadzone = y["deadzone"] ? y["deadzone"].as<double>() : 0.05;
  } catch (const YAML::Exception& e) {
    throw core::ConfigError(path + ": name, axes_count and buttons_count are required (" + e.what() + ")");
  }
  if (l.axes_count < 1 || l.axes_count > 32 || l.buttons_count < 1 || l.buttons_count > 32)
    throw core::ConfigError(path + ": axes_count and buttons_count must be 1..32");
  if (!(l.deadzone >= 0.0 && l.deadzone <= 0.9)) throw core::ConfigError(path + ".deadzone: must be in [0, 0.9]");
  l.axis = Indices(y["axes"], kAxisNames, l.axes_count, path + ": axes");
  l.button = Indices(y["buttons"], kButtonNames, l.buttons_count, path + ": buttons");
  return l;
}

std::vector<PadLayout> LoadPadLayouts(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<PadLayout> out;
  for (const auto& f : files) out.push_back(LoadPadLayout(f));
  return out;
}

const PadLayout& ChooseLayout(const std::vector<PadLayout>& layouts, const std::string& requested,
                              const std::string& device_name, int axes, int buttons) {
  std::string known;
  for (const auto& l : layouts) known += (known.empty() ? "" : ", ") + l.name;
  if (!requested.empty() && requested != "auto") {
    for (const auto& l : layouts)
      if (l.name == requested) return l;
    throw core::ConfigError("joystick layout '" + requested + "' unknown (layouts: " + known + ")");
  }
  for (const auto& l : layouts)
    for (const auto& n : l.match_names)
      if (!device_name.empty() && device_name == n && l.axes_count == axes && l.buttons_count == buttons) return l;
  for (const auto& l : layouts)
    if (l.axes_count == axes && l.buttons_count == buttons) return l;
  throw core::ConfigError("no joystick layout for '" + device_name + "' with " + std::to_string(axes) + " axes and " +
                          std::to_string(buttons) + " buttons (layouts: " + known +
                          "); add one to config/joystick/ or pass --layout");
}

double NormaliseAxis(int raw, double deadzone) {
  const double v = -static_cast<double>(raw) / 32767.0;
  if (std::abs(v) <= deadzone) return 0.0;
  const double scaled = (v - std::copysign(deadzone, v)) / (1.0 - deadzone);
  return std::clamp(scaled, -1.0, 1.0);
}

bool PadState::Apply(const js_event& e) {
  const uint8_t type = e.type & static_cast<uint8_t>(~JS_EVENT_INIT);
  const bool init = (e.type & JS_EVENT_INIT) != 0;
  if ((type != JS_EVENT_AXIS && type != JS_EVENT_BUTTON) || e.number >= 32) {
    ++ignored_;
    return false;
  }
  if (type == JS_EVENT_AXIS) {
    axes_seen_ = std::max(axes_seen_, e.number + 1);
    if (!init) moved_[e.number] = true;
    axes_[e.number] = moved_[e.number] ? e.value : 0;
  } else {
    buttons_seen_ = std::max(buttons_seen_, e.number + 1);
    buttons_[e.number] = e.value != 0;
  }
  return true;
}

void PadState::ReleaseAll() {
  axes_.fill(0);
  buttons_.fill(false);
}

double PadState::Get(const PadLayout& l, Axis a) const {
  return NormaliseAxis(axes_[static_cast<size_t>(l.axis[static_cast<size_t>(a)])], l.deadzone);
}

bool PadState::Pressed(const PadLayout& l, Button b) const {
  return buttons_[static_cast<size_t>(l.button[static_cast<size_t>(b)])];
}

uint32_t PadState::ButtonMask() const {
  uint32_t m = 0;
  for (size_t i = 0; i < buttons_.size(); ++i) m |= buttons_[i] ? (1u << i) : 0u;
  return m;
}

}  // namespace delta::teleop
