#pragma once
// The scenarios `delta scenario run NAME` knows (RunScenario), for usage lines and errors.
#include <string_view>

namespace delta::tools {

inline constexpr std::string_view kScenarioNames =
    "hover|circle|aerial_transform|failsafe_mocap_loss|stand_up|roll_straight|roll_circle|air_ground|disturbance|drill|"
    "safe_stop";

}  // namespace delta::tools
