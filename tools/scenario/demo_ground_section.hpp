#pragma once
// The ground section of the demo report: stand_up (min-jerk and linear), disturbance,
// roll_straight, roll_circle and air_ground runs, their metrics next to the paper's, the plots,
// and the air/ground energy comparison (also written to OUT/energy.json).
#include <ostream>
#include <string>

#include "delta/runtime/dds_config.hpp"

namespace delta::tools {

// Runs the scenarios into OUT/<name>/ and appends the section; true when all passed.
// `circle_energy_per_m_J`: the circle flight's energy per metre from the flight section.
bool WriteGroundSection(std::ostream& report, const runtime::DdsConfig& dds, const std::string& out, unsigned seed,
                        double circle_energy_per_m_J);

}  // namespace delta::tools
