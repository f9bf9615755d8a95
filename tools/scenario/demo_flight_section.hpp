#pragma once
// The flight section of the demo report: hover, circle, aerial_transform and failsafe_mocap_loss
// runs, their metrics next to the paper's, and the plots.
#include <ostream>
#include <string>

#include "delta/runtime/dds_config.hpp"

namespace delta::tools {

// Runs the scenarios into OUT/<name>/ and appends the section to `report`; true when all passed.
// `circle_energy_per_m_J`: the circle flight's energy per metre (for the air/ground comparison).
bool WriteFlightSection(std::ostream& report, const runtime::DdsConfig& dds, const std::string& out, unsigned seed,
                        double* circle_energy_per_m_J);

}  // namespace delta::tools
