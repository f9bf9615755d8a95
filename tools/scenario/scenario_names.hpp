#pragma once
// The names of the scenarios, in the one naming style of the CLI: on the command line every
// multi-word name is kebab-case like the flags (`delta scenario run aerial-transform`,
// `delta cmd force-land`, `delta analyze joint-torque`), and the snake_case spelling is an alias
// (`aerial_transform` still works). In data — file names, the `scenario` field of metrics.json,
// JSON keys, CSV columns — a name is an identifier and snake_case (`aerial_transform.csv`).
#include <algorithm>
#include <string>
#include <string_view>

namespace delta::tools {

inline constexpr std::string_view kScenarioNames =
    "hover|circle|aerial-transform|failsafe-mocap-loss|stand-up|roll-straight|roll-circle|air-ground|disturbance|drill|"
    "safe-stop|ee-reach|button-push|door-open|joystick-reach|joystick-button|joystick-door|grasp-flight|grasp-mass-"
    "sweep|transport";

// A command-line name in the CLI's spelling: snake_case aliases become kebab-case.
inline std::string CliName(std::string name) {
  std::replace(name.begin(), name.end(), '_', '-');
  return name;
}

// A scenario's identifier in data (its files and metrics), from either spelling.
inline std::string ScenarioId(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

}  // namespace delta::tools
